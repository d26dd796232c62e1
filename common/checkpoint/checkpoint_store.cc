#include "common/checkpoint/checkpoint_store.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "common/util/atomic_file.h"
#include "common/util/crc32.h"

namespace cfsnav::checkpoint {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kCheckpointPrefix = "ckpt-";
constexpr std::string_view kPinnedPrefix = "pinned-";
constexpr std::size_t kUpdateDigits = 12;

// <prefix><12 digits>.pb
bool HasNameForm(const std::string& name, std::string_view prefix) {
  return name.size() == prefix.size() + kUpdateDigits + 3 && name.starts_with(prefix) && name.ends_with(".pb");
}

bool IsCheckpointName(const std::string& name) { return HasNameForm(name, kCheckpointPrefix); }

// The regular files of `dir` whose names have `prefix`'s form, oldest first.
std::vector<std::string> ListNamed(const std::string& dir, std::string_view prefix) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && HasNameForm(e.path().filename().string(), prefix)) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());  // zero-padded update counts sort by age
  return files;
}

// A NaN under a valid CRC is a diverged learner's state: resuming from it, or flying it, is no
// better than a corrupt file.
Status CheckFinite(const Payload& payload, const std::string& name) {
  const auto check = [&](const Tensor& t, const std::string& what) -> Status {
    for (int i = 0; i < t.values_size(); ++i) {
      if (!std::isfinite(t.values(i))) {
        return DataLoss(name + ": " + what + " \"" + t.name() + "\" value " + std::to_string(i) + " is not finite");
      }
    }
    return Status::Ok();
  };
  for (const Tensor& t : payload.parameters()) CFSNAV_RETURN_IF_ERROR(check(t, "parameter"));
  for (const Optimizer& o : payload.optimizers()) {
    for (const Tensor& t : o.first_moments()) CFSNAV_RETURN_IF_ERROR(check(t, o.name() + " optimiser's first moment"));
    for (const Tensor& t : o.second_moments())
      CFSNAV_RETURN_IF_ERROR(check(t, o.name() + " optimiser's second moment"));
  }
  for (int i = 0; i < payload.policy_size(); ++i) {
    if (!std::isfinite(payload.policy(i))) {
      return DataLoss(name + ": policy value " + std::to_string(i) + " is not finite");
    }
  }
  return Status::Ok();
}

}  // namespace

CheckpointStore::CheckpointStore(std::string run_dir, int keep_last)
    : dir_((fs::path(run_dir) / "checkpoints").string()), keep_last_(std::max(1, keep_last)) {}

std::vector<std::string> CheckpointStore::List() const { return ListNamed(dir_, kCheckpointPrefix); }

std::string CheckpointStore::PathOf(int64_t updates) const {
  char name[32];
  std::snprintf(name, sizeof(name), "ckpt-%012lld.pb", static_cast<long long>(updates));
  return (fs::path(dir_) / name).string();
}

std::vector<std::string> CheckpointStore::ListPinned() const { return ListNamed(dir_, kPinnedPrefix); }

Status CheckpointStore::Write(const Payload& payload) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return Internal("cannot create " + dir_ + ": " + ec.message());
  Checkpoint file;
  if (!payload.SerializeToString(file.mutable_payload())) return Internal("cannot serialise the checkpoint payload");
  file.set_crc32(Crc32(std::as_bytes(std::span(file.payload().data(), file.payload().size()))));
  std::string bytes;
  if (!file.SerializeToString(&bytes)) return Internal("cannot serialise the checkpoint");

  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(PathOf(payload.updates()), bytes));
  const auto files = List();
  for (std::size_t i = 0; i + keep_last_ < files.size(); ++i) fs::remove(files[i], ec);
  return Status::Ok();
}

std::string CheckpointStore::BestPath() const { return (fs::path(dir_) / "best.pb").string(); }

Status CheckpointStore::WriteBest(std::string_view checkpoint_bytes) const {
  CFSNAV_RETURN_IF_ERROR(ParseCheckpoint(checkpoint_bytes, "the best checkpoint").status());
  return WriteFileAtomically(BestPath(), checkpoint_bytes);
}

Expected<std::string> CheckpointStore::Pin(const std::string& checkpoint_file) const {
  const std::optional<int64_t> updates = UpdatesOfName(checkpoint_file);
  if (!updates || !IsCheckpointName(fs::path(checkpoint_file).filename().string())) {
    return InvalidArgument(checkpoint_file + ": not a checkpoint file's name");
  }
  char name[40];
  std::snprintf(name, sizeof(name), "pinned-%012lld.pb", static_cast<long long>(*updates));
  const std::string pinned = (fs::path(dir_) / name).string();
  std::error_code ec;
  fs::remove(pinned, ec);
  fs::create_hard_link(checkpoint_file, pinned, ec);
  if (ec) return NotFound("cannot pin " + checkpoint_file + ": " + ec.message());
  return pinned;
}

void CheckpointStore::Unpin(const std::string& pinned) {
  std::error_code ec;
  fs::remove(pinned, ec);
}

std::optional<int64_t> CheckpointStore::UpdatesOfName(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  const std::size_t digits_at = IsCheckpointName(name)             ? kCheckpointPrefix.size()
                                : HasNameForm(name, kPinnedPrefix) ? kPinnedPrefix.size()
                                                                   : 0;
  if (digits_at == 0) return std::nullopt;
  int64_t updates = 0;
  for (char c : name.substr(digits_at, kUpdateDigits)) {
    if (c < '0' || c > '9') return std::nullopt;
    updates = updates * 10 + (c - '0');
  }
  return updates;
}

Expected<Payload> ParseCheckpoint(std::string_view bytes, const std::string& name, uint32_t* crc32) {
  Checkpoint file;
  if (!file.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) || !file.has_payload() || !file.has_crc32()) {
    return DataLoss(name + ": not a checkpoint (truncated or corrupt)");
  }
  const uint32_t crc = Crc32(std::as_bytes(std::span(file.payload().data(), file.payload().size())));
  if (crc != file.crc32()) return DataLoss(name + ": CRC mismatch (corrupt)");
  Payload payload;
  if (!payload.ParseFromString(file.payload())) return DataLoss(name + ": payload does not parse");
  CFSNAV_RETURN_IF_ERROR(CheckFinite(payload, name));
  if (crc32 != nullptr) *crc32 = crc;
  return payload;
}

Expected<Payload> ReadCheckpoint(const std::string& path, uint32_t* crc32) {
  CFSNAV_ASSIGN_OR_RETURN(const std::string bytes, ReadWholeFile(path));
  return ParseCheckpoint(bytes, path, crc32);
}

Expected<Payload> CheckpointStore::LoadNewestValid(std::string* loaded_path, uint32_t* crc32) const {
  const auto files = List();
  if (files.empty()) return NotFound("no checkpoint in " + dir_);
  std::string why;
  for (auto it = files.rbegin(); it != files.rend(); ++it) {
    auto payload = ReadCheckpoint(*it, crc32);
    if (payload.ok()) {
      if (loaded_path != nullptr) *loaded_path = *it;
      return payload;
    }
    spdlog::warn("skipping checkpoint {}", payload.status().message());
    why += (why.empty() ? "" : "; ") + payload.status().message();
  }
  return DataLoss("every checkpoint in " + dir_ + " is corrupt (" + std::to_string(files.size()) + "): " + why);
}

Expected<std::vector<std::string>> CheckpointStore::SetAsideCorrupt() const {
  std::vector<std::string> moved;
  for (const std::string& file : List()) {
    if (ReadCheckpoint(file).ok()) continue;
    const std::string aside = file + std::string(kCorruptSuffix);
    std::error_code ec;
    fs::rename(file, aside, ec);
    if (ec) return Internal("cannot set " + file + " aside as " + aside + ": " + ec.message());
    moved.push_back(aside);
  }
  return moved;
}

}  // namespace cfsnav::checkpoint
