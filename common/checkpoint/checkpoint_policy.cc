#include "common/checkpoint/checkpoint_policy.h"

#include <filesystem>

#include "common/checkpoint/checkpoint_store.h"
#include "common/config/config_loader.h"

namespace cfsnav::checkpoint {

Expected<CheckpointPolicy> LoadCheckpointPolicy(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return NotFound("checkpoint " + path + ": no such file or run directory");
  CheckpointPolicy out;
  Expected<Payload> payload = NotFound("");
  if (fs::is_directory(path, ec)) {
    payload = CheckpointStore(path, 1).LoadNewestValid(&out.source, &out.crc32);
    if (!payload.ok()) return NotFound("checkpoint " + path + ": " + payload.status().message());
  } else {
    out.source = path;
    payload = ReadCheckpoint(path, &out.crc32);
    // A corrupt file the user named is bad input, not an internal failure.
    if (!payload.ok()) return InvalidArgument("checkpoint " + payload.status().message());
  }
  if (payload->policy_size() == 0) {
    return InvalidArgument("checkpoint " + out.source + ": holds no policy (written before checkpoints carried one)");
  }
  CFSNAV_ASSIGN_OR_RETURN(out.config, ParseConfigText(payload->config_text(), out.source + " (config_text)"));
  out.policy.assign(payload->policy().begin(), payload->policy().end());
  out.fingerprint = payload->architecture_fingerprint();
  out.updates = payload->updates();
  return out;
}

}  // namespace cfsnav::checkpoint
