#include "common/metrics/metrics_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <utility>

#include <spdlog/spdlog.h>

#include "common/metrics/training_keys.h"

namespace cfsnav::metrics {

Expected<MetricsLog> MetricsLog::Open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return InvalidArgument("learner.run_dir: cannot append to " + path + ": " + std::strerror(errno));
  // Back from the end to the last newline: whatever follows it is a torn line.
  const off_t size = ::lseek(fd, 0, SEEK_END);
  off_t keep = size;
  char c = 0;
  while (keep > 0 && ::pread(fd, &c, 1, keep - 1) == 1 && c != '\n') --keep;
  if (keep < size) {
    if (::ftruncate(fd, keep) != 0) {
      ::close(fd);
      return Internal("cannot cut the torn last line of " + path + ": " + std::strerror(errno));
    }
    spdlog::warn("{}: cut a torn last line ({} bytes) that a crash left", path, size - keep);
  }
  return MetricsLog(fd, path);
}

MetricsLog::MetricsLog(MetricsLog&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)) {}

MetricsLog& MetricsLog::operator=(MetricsLog&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

MetricsLog::~MetricsLog() {
  if (fd_ >= 0) ::close(fd_);
}

Status MetricsLog::Append(const MetricsRecord& record) {
  const std::string line = record.ToJson() + "\n";
  const off_t before = ::lseek(fd_, 0, SEEK_END);
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      if (before >= 0) (void)::ftruncate(fd_, before);  // no fragment for the next line to join
      return ResourceExhausted("cannot append to " + path_ + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  return Status::Ok();
}

Expected<std::vector<MetricsRecord>> ReadMetricsLog(const std::string& path, int* skipped) {
  std::ifstream in(path);
  if (!in) return NotFound(path + ": cannot open metrics log");
  std::vector<MetricsRecord> records;
  int bad = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto record = MetricsRecord::Parse(line);
    const std::optional<double> update = record.ok() ? record->Get(training::kUpdate) : std::nullopt;
    if (!update || !std::isfinite(*update)) {
      ++bad;
      continue;
    }
    records.push_back(std::move(*record));
  }
  if (skipped != nullptr) *skipped = bad;
  if (records.empty()) return InvalidArgument(path + ": no metrics lines (one JSON object with \"update\" per line)");
  return records;
}

}  // namespace cfsnav::metrics
