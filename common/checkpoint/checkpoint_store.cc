#include "common/checkpoint/checkpoint_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "common/util/crc32.h"

namespace cfsnav::checkpoint {
namespace {

namespace fs = std::filesystem;

std::string ErrnoText(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

Status WriteAll(int fd, const std::string& bytes, const std::string& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return ResourceExhausted(ErrnoText("cannot write", path));
    }
    done += static_cast<std::size_t>(n);
  }
  return Status::Ok();
}

bool IsCheckpointName(const std::string& name) {
  return name.size() == 20 && name.rfind("ckpt-", 0) == 0 && name.substr(17) == ".pb";
}

}  // namespace

CheckpointStore::CheckpointStore(std::string run_dir, int keep_last)
    : dir_((fs::path(run_dir) / "checkpoints").string()), keep_last_(std::max(1, keep_last)) {}

std::vector<std::string> CheckpointStore::List() const {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    if (e.is_regular_file() && IsCheckpointName(e.path().filename().string())) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());  // zero-padded update counts sort by age
  return files;
}

Status CheckpointStore::Write(const Payload& payload) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return Internal("cannot create " + dir_ + ": " + ec.message());
  Checkpoint file;
  if (!payload.SerializeToString(file.mutable_payload())) return Internal("cannot serialise the checkpoint payload");
  file.set_crc32(Crc32(std::as_bytes(std::span(file.payload().data(), file.payload().size()))));
  std::string bytes;
  if (!file.SerializeToString(&bytes)) return Internal("cannot serialise the checkpoint");

  char name[32];
  std::snprintf(name, sizeof(name), "ckpt-%012lld.pb", static_cast<long long>(payload.updates()));
  const std::string final_path = (fs::path(dir_) / name).string();
  const std::string tmp_path = final_path + ".tmp";
  const int fd = ::open(tmp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return ResourceExhausted(ErrnoText("cannot create", tmp_path));
  Status s = WriteAll(fd, bytes, tmp_path);
  if (s.ok() && ::fsync(fd) != 0) s = ResourceExhausted(ErrnoText("cannot fsync", tmp_path));
  if (::close(fd) != 0 && s.ok()) s = ResourceExhausted(ErrnoText("cannot close", tmp_path));
  if (!s.ok()) {
    ::unlink(tmp_path.c_str());  // the earlier checkpoints stay as they were
    return s;
  }
  if (::rename(tmp_path.c_str(), final_path.c_str()) != 0) {
    const Status r = Internal(ErrnoText("cannot rename into", final_path));
    ::unlink(tmp_path.c_str());
    return r;
  }
  if (const int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);  // the rename itself survives a crash
    ::close(dfd);
  }
  const auto files = List();
  for (std::size_t i = 0; i + keep_last_ < files.size(); ++i) fs::remove(files[i], ec);
  return Status::Ok();
}

Expected<Payload> ParseCheckpoint(std::string_view bytes, const std::string& name) {
  Checkpoint file;
  if (!file.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) || !file.has_payload() || !file.has_crc32()) {
    return DataLoss(name + ": not a checkpoint (truncated or corrupt)");
  }
  const uint32_t crc = Crc32(std::as_bytes(std::span(file.payload().data(), file.payload().size())));
  if (crc != file.crc32()) return DataLoss(name + ": CRC mismatch (corrupt)");
  Payload payload;
  if (!payload.ParseFromString(file.payload())) return DataLoss(name + ": payload does not parse");
  return payload;
}

Expected<Payload> ReadCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound(path + ": cannot open checkpoint");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseCheckpoint(buffer.str(), path);
}

Expected<Payload> CheckpointStore::LoadNewestValid(std::string* loaded_path) const {
  const auto files = List();
  for (auto it = files.rbegin(); it != files.rend(); ++it) {
    auto payload = ReadCheckpoint(*it);
    if (payload.ok()) {
      if (loaded_path != nullptr) *loaded_path = *it;
      return payload;
    }
    spdlog::warn("skipping checkpoint {}", payload.status().message());
  }
  return NotFound("no valid checkpoint in " + dir_);
}

}  // namespace cfsnav::checkpoint
