#include "common/obs/observation_record.h"

#include <cmath>
#include <cstring>

namespace cfsnav::obs {
namespace {

constexpr std::string_view kMagic = "CFSNVOBS";
constexpr uint32_t kVersion = 1;
constexpr int kMaxDimension = 4096;

template <typename T>
void Put(T v, std::string* out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  out->append(bytes, sizeof(T));
}

// Reads little-endian values in order; `ok` turns false at the end of the bytes.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    T v{};
    if (at_ + sizeof(T) > bytes_.size()) {
      ok_ = false;
      return v;
    }
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  bool ok() const { return ok_; }
  bool done() const { return at_ == bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - at_; }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

}  // namespace

std::string RecordingBytes(const Recording& r) {
  std::string out(kMagic);
  const RecordingHeader& h = r.header;
  Put<uint32_t>(kVersion, &out);
  for (int v : {h.frames, h.height, h.width, h.episode}) Put<int32_t>(v, &out);
  Put<uint64_t>(h.episode_seed, &out);
  for (double v : {h.horizontal_fov_deg, h.min_range, h.max_range}) Put<double>(v, &out);
  for (const RecordedStep& s : r.steps) {
    Put<int32_t>(s.step, &out);
    Put<int32_t>(s.uav, &out);
    for (float v : s.depth_m) Put<float>(v, &out);
    for (const auto* a : {&s.goal, &s.velocity, &s.command}) {
      for (float v : *a) Put<float>(v, &out);
    }
  }
  return out;
}

Expected<Recording> ParseRecording(std::string_view bytes, const std::string& name) {
  const auto bad = [&](const std::string& what) { return InvalidArgument(name + ": " + what); };
  if (bytes.substr(0, kMagic.size()) != kMagic) return bad("not an observation recording (no \"CFSNVOBS\" magic)");
  Reader in(bytes.substr(kMagic.size()));
  Recording r;
  RecordingHeader& h = r.header;
  const uint32_t version = in.Get<uint32_t>();
  h.frames = in.Get<int32_t>();
  h.height = in.Get<int32_t>();
  h.width = in.Get<int32_t>();
  h.episode = in.Get<int32_t>();
  h.episode_seed = in.Get<uint64_t>();
  h.horizontal_fov_deg = in.Get<double>();
  h.min_range = in.Get<double>();
  h.max_range = in.Get<double>();
  if (!in.ok()) return bad("truncated header");
  if (version != kVersion) return bad("version " + std::to_string(version) + "; this reader knows 1");
  const std::pair<const char*, int> dims[] = {{"frames", h.frames}, {"height", h.height}, {"width", h.width}};
  for (const auto& [field, v] : dims) {
    if (v < 1 || v > kMaxDimension) return bad(std::string(field) + " is " + std::to_string(v) + ": not in [1, 4096]");
  }
  const std::pair<const char*, double> positive[] = {
      {"horizontal_fov_deg", h.horizontal_fov_deg}, {"min_range", h.min_range}, {"max_range", h.max_range}};
  for (const auto& [field, v] : positive) {
    if (!std::isfinite(v) || v <= 0) return bad(std::string(field) + " is " + std::to_string(v) + ": must be positive");
  }
  if (h.min_range >= h.max_range) return bad("min_range is not below max_range");
  const std::size_t depth = static_cast<std::size_t>(h.frames) * h.height * h.width;
  const std::size_t record_bytes = 8 + 4 * (depth + 9);
  if (in.remaining() % record_bytes != 0) {
    return bad("record " + std::to_string(in.remaining() / record_bytes) + " is truncated");
  }
  r.steps.reserve(in.remaining() / record_bytes);
  while (!in.done()) {
    RecordedStep s;
    s.step = in.Get<int32_t>();
    s.uav = in.Get<int32_t>();
    if (s.step < 0 || s.uav < 0) {
      return bad("record " + std::to_string(r.steps.size()) + " has step " + std::to_string(s.step) + ", uav " +
                 std::to_string(s.uav));
    }
    s.depth_m.resize(depth);
    for (float& v : s.depth_m) v = in.Get<float>();
    for (auto* a : {&s.goal, &s.velocity, &s.command}) {
      for (float& v : *a) v = in.Get<float>();
    }
    r.steps.push_back(std::move(s));
  }
  return r;
}

}  // namespace cfsnav::obs
