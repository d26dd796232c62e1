// Fuzzes what a learner does with a checkpoint file when it resumes: ParseCheckpoint (the bytes
// ReadCheckpoint reads: framing, CRC, payload) then SacAgent::LoadState (names, shapes, the
// optimisers, the generator state) on a small agent. The first byte picks what the rest is:
//   0: a checkpoint file as found on disk;
//   1: a payload, framed with a valid CRC (a file that is whole but was not written by us);
//   2: protobuf fields merged into a valid checkpoint of this agent (wrong tensors, counts,
//      optimiser moments, ... in an otherwise good file), framed with a valid CRC.
// Properties: no crash, leak or hang; a refused checkpoint changes nothing in the agent.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <string>

#include "common/checkpoint/checkpoint_store.h"
#include "common/util/crc32.h"
#include "learner/sac/sac_agent.h"
#include "tests/fuzz/small_config.h"

namespace {

using cfsnav::learner::sac::SacAgent;

std::unique_ptr<SacAgent> MakeAgent() {
  const cfsnav::config::Config config = cfsnav::fuzz::SmallConfig();
  return std::make_unique<SacAgent>(cfsnav::policy::PolicySpecFromConfig(config),
                                    cfsnav::learner::sac::SacOptionsFromConfig(config), 1);
}

std::string Framed(const std::string& payload) {
  cfsnav::checkpoint::Checkpoint file;
  file.set_payload(payload);
  file.set_crc32(cfsnav::Crc32(std::as_bytes(std::span(payload.data(), payload.size()))));
  return file.SerializeAsString();
}

std::string StateOf(SacAgent* agent) {
  cfsnav::checkpoint::Payload p;
  agent->SaveState(&p);
  return p.SerializeAsString();
}

struct Fixture {
  std::unique_ptr<SacAgent> agent = MakeAgent();
  std::string valid_payload = StateOf(agent.get());
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static Fixture* fixture = new Fixture();  // lives for the process, like a learner's agent
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::string file;
  switch (data[0] % 3) {
    case 0:
      file = rest;
      break;
    case 1:
      file = Framed(rest);
      break;
    default: {
      cfsnav::checkpoint::Payload p;
      if (!p.ParseFromString(fixture->valid_payload) || !p.MergeFromString(rest)) return 0;
      file = Framed(p.SerializeAsString());
    }
  }
  const auto payload = cfsnav::checkpoint::ParseCheckpoint(file, "<fuzz>");
  if (!payload.ok()) return 0;
  const std::string before = StateOf(fixture->agent.get());
  if (!fixture->agent->LoadState(*payload).ok()) {
    if (StateOf(fixture->agent.get()) != before) std::abort();  // a refused checkpoint changed the agent
    return 0;
  }
  // Accepted: back to the agent's own state, so that every input starts from the same one.
  cfsnav::checkpoint::Payload original;
  if (!original.ParseFromString(fixture->valid_payload) || !fixture->agent->LoadState(original).ok()) std::abort();
  return 0;
}
