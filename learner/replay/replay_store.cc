#include "learner/replay/replay_store.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>

#include <spdlog/spdlog.h>

#include "common/util/atomic_file.h"
#include "learner/replay/replay_files.h"

namespace cfsnav::learner::replay {
namespace {

namespace fs = std::filesystem;
namespace pb = cfsnav::replay;

constexpr char kSegmentPrefix[] = "segment-", kSegmentSuffix[] = ".seg";
constexpr char kManifestPrefix[] = "manifest-", kManifestSuffix[] = ".man";

std::string Numbered(const char* prefix, uint64_t n, const char* suffix) {
  char name[48];
  std::snprintf(name, sizeof(name), "%s%012llu%s", prefix, static_cast<unsigned long long>(n), suffix);
  return name;
}

// The number in a file name of ours, or nullopt.
std::optional<uint64_t> NumberOf(const std::string& name, const std::string& prefix, const std::string& suffix) {
  if (name.size() != prefix.size() + 12 + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.substr(prefix.size() + 12) != suffix) {
    return std::nullopt;
  }
  const std::string digits = name.substr(prefix.size(), 12);
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) return std::nullopt;
  return std::stoull(digits);
}

// Files of one kind in `dir`, by number, oldest first.
std::vector<std::pair<uint64_t, std::string>> Listed(const std::string& dir, const char* prefix, const char* suffix) {
  std::vector<std::pair<uint64_t, std::string>> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const auto n = NumberOf(e.path().filename().string(), prefix, suffix);
    if (n && e.is_regular_file(ec)) files.emplace_back(*n, e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

Expected<pb::Manifest> ReadManifest(const std::string& path) {
  CFSNAV_ASSIGN_OR_RETURN(const std::string bytes, ReadWholeFile(path));
  return DecodeManifest(bytes, path);
}

// A segment file as its manifest describes it: whole, of the recorded size and CRC.
Expected<std::string> ReadSegmentFile(const std::string& dir, const pb::SegmentRef& ref) {
  const std::string path = (fs::path(dir) / Numbered(kSegmentPrefix, ref.id(), kSegmentSuffix)).string();
  CFSNAV_ASSIGN_OR_RETURN(std::string bytes, ReadWholeFile(path));
  CFSNAV_RETURN_IF_ERROR(CheckSealed(FileKind::kSegment, bytes, path));
  if (static_cast<int64_t>(bytes.size()) != ref.file_bytes() || SealedCrc(bytes) != ref.crc32()) {
    return DataLoss(path + ": not the segment its manifest names (size or CRC differ)");
  }
  return bytes;
}

// A segment's frames and transitions, checked against the buffer's shape.
Expected<ReplayChunk> ReadChunk(const std::string& dir, const pb::SegmentRef& ref, std::size_t frame_bytes, int stack) {
  const std::string name = Numbered(kSegmentPrefix, ref.id(), kSegmentSuffix);
  CFSNAV_ASSIGN_OR_RETURN(const std::string bytes, ReadSegmentFile(dir, ref));
  CFSNAV_ASSIGN_OR_RETURN(const pb::Segment segment, DecodeSegment(bytes, name));
  if (segment.id() != ref.id()) return DataLoss(name + ": holds segment " + std::to_string(segment.id()));
  return ChunkFromSegment(segment, frame_bytes, stack, name);
}

RunState RunStateOf(const pb::Manifest& m) {
  RunState s;
  s.updates = m.updates();
  s.env_steps = m.env_steps();
  s.episodes = m.episodes();
  s.wall_time_s = m.wall_time_s();
  s.limiter_inserts = m.limiter_inserts();
  s.limiter_samples = m.limiter_samples();
  for (const pb::ActorSeq& a : m.last_seq()) s.last_seq[a.actor_id()] = a.seq();
  return s;
}

ReplayMark MarkOf(const pb::Manifest& m) {
  ReplayMark mark;
  mark.next_frame_id = m.next_frame_id();
  mark.inserted = m.inserted();
  for (const pb::OpenEpisode& e : m.open_episodes()) {
    if (e.vec_size() != obs::kVectorObsDim) continue;
    OpenEpisode& o = mark.open_episodes.emplace_back();
    o.stream = e.stream();
    o.history.assign(e.history().begin(), e.history().end());
    std::copy(e.vec().begin(), e.vec().end(), o.vec.begin());
  }
  return mark;
}

}  // namespace

ReplayStore::ReplayStore(ReplayStoreOptions options)
    : options_(std::move(options)), dir_((fs::path(options_.run_dir) / "replay").string()) {
  options_.keep_manifests = std::max(1, options_.keep_manifests);
  options_.segment_transitions = std::max<int64_t>(1, options_.segment_transitions);
}

int64_t ReplayStore::WorkingBytes(const ReplayOptions& o, int64_t segment_transitions) {
  const auto per_transition =
      static_cast<int64_t>(o.observation.FrameBytes() * 5 / 4 + (o.observation.frames + 1 + 2) * sizeof(uint64_t) +
                           (2 * obs::kVectorObsDim + obs::kActionDim + 2) * sizeof(float));
  return 3 * segment_transitions * per_transition;
}

int64_t ReplayStore::DiskBytes() const {
  int64_t total = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    if (e.is_regular_file(ec)) total += static_cast<int64_t>(e.file_size(ec));
  }
  return total;
}

std::vector<std::string> ReplayStore::Manifests() const {
  std::vector<std::string> out;
  for (auto& [n, path] : Listed(dir_, kManifestPrefix, kManifestSuffix)) out.push_back(path);
  return out;
}

Expected<RestoreReport> ReplayStore::Restore(ReplayBuffer* buffer) {
  // New files never take a number an old one has, read or not.
  for (const auto& [n, path] : Listed(dir_, kSegmentPrefix, kSegmentSuffix))
    next_segment_id_ = std::max(next_segment_id_, n + 1);
  const auto manifests = Listed(dir_, kManifestPrefix, kManifestSuffix);
  if (!manifests.empty()) next_generation_ = manifests.back().first + 1;
  RestoreReport report;
  for (auto it = manifests.rbegin(); it != manifests.rend(); ++it) {
    auto manifest = ReadManifest(it->second);
    if (!manifest.ok()) {
      report.problems.push_back("skipping " + manifest.status().message());
      continue;
    }
    const int stack = buffer->options().observation.frames;
    if (manifest->frame_bytes() != buffer->frame_bytes() || manifest->stack_frames() != static_cast<uint32_t>(stack)) {
      return FailedPrecondition(it->second + " holds frames of " + std::to_string(manifest->frame_bytes()) +
                                " bytes in stacks of " + std::to_string(manifest->stack_frames()) +
                                "; this config has " + std::to_string(buffer->frame_bytes()) + " and " +
                                std::to_string(stack) + ": replay starts empty");
    }
    if (manifest->next_frame_id() > static_cast<uint64_t>(kMaxCount) || manifest->inserted() < 0 ||
        manifest->inserted() > kMaxCount) {
      report.problems.push_back("skipping " + it->second + ": next_frame_id or inserted out of range (corrupt)");
      continue;
    }
    report.manifest = it->second;
    report.manifest_updates = manifest->updates();
    report.state = RunStateOf(*manifest);
    for (const pb::SegmentRef& ref : manifest->segments()) {
      auto chunk = ReadChunk(dir_, ref, buffer->frame_bytes(), stack);
      // A gap before this segment (one that did not read) starts the buffer anew from here.
      if (chunk.ok() && chunk->transitions() > 0 && chunk->first_seq != buffer->inserted()) segments_.clear();
      const Status restored = chunk.ok() ? buffer->RestoreChunk(*chunk) : chunk.status();
      if (!restored.ok()) {
        report.problems.push_back("skipping " + restored.message());
        continue;
      }
      segments_.push_back(ref);
    }
    report.open_episodes = buffer->FinishRestore(MarkOf(*manifest));
    const ReplayMark now = buffer->Mark();
    persisted_frames_end_ = now.next_frame_id;
    persisted_seq_end_ = now.inserted;
    report.transitions = buffer->size();
    for (const pb::SegmentRef& ref : segments_)
      report.frames += static_cast<int64_t>(ref.end_frame_id() - ref.first_frame_id());
    return report;
  }
  std::string why = "no replay manifest in " + dir_;
  for (const std::string& p : report.problems) why += "; " + p;
  return NotFound(why);
}

Status ReplayStore::WriteSegment(const ReplayBuffer& buffer, const ReplayMark& mark, PersistReport* report) {
  const uint64_t frames_from = std::max(persisted_frames_end_, mark.oldest_frame_id);
  const int64_t seq_from = std::max(persisted_seq_end_, mark.oldest_seq);
  const int64_t seq_to = std::min(mark.inserted, seq_from + options_.segment_transitions);
  ReplayChunk chunk;
  report->longest_lock_ms = std::max(report->longest_lock_ms, buffer.CopyTransitions(seq_from, seq_to, &chunk));
  // The frames these transitions name; the last segment of a persist takes every frame stored.
  uint64_t frames_to = mark.next_frame_id;
  if (seq_to < mark.inserted && !chunk.transition_frame_ids.empty()) {
    frames_to = std::clamp(*std::max_element(chunk.transition_frame_ids.begin(), chunk.transition_frame_ids.end()) + 1,
                           frames_from, mark.next_frame_id);
  }
  report->longest_lock_ms = std::max(report->longest_lock_ms, buffer.CopyFrames(frames_from, frames_to, &chunk));
  const uint64_t id = next_segment_id_++;
  const std::string bytes =
      EncodeSegment(SegmentFromChunk(id, buffer.frame_bytes(), buffer.options().observation.frames, chunk));
  CFSNAV_RETURN_IF_ERROR(
      WriteFileAtomically((fs::path(dir_) / Numbered(kSegmentPrefix, id, kSegmentSuffix)).string(), bytes));
  pb::SegmentRef& ref = segments_.emplace_back();
  ref.set_id(id);
  ref.set_first_frame_id(frames_from);
  ref.set_end_frame_id(frames_to);
  ref.set_first_seq(chunk.transitions() > 0 ? chunk.first_seq : seq_from);
  ref.set_end_seq(seq_to);
  ref.set_file_bytes(static_cast<int64_t>(bytes.size()));
  ref.set_crc32(SealedCrc(bytes));
  persisted_frames_end_ = frames_to;
  persisted_seq_end_ = seq_to;
  ++report->segments_written;
  report->bytes_written += static_cast<int64_t>(bytes.size());
  return Status::Ok();
}

Expected<PersistReport> ReplayStore::Persist(const ReplayBuffer& buffer, const RunState& state) {
  const auto started = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return Internal("cannot create " + dir_ + ": " + ec.message());
  PersistReport report;
  const ReplayMark mark = buffer.Mark();
  // A buffer that wrapped past the cursor since the last persist: what it overwrote is gone.
  while (std::max(persisted_seq_end_, mark.oldest_seq) < mark.inserted ||
         std::max(persisted_frames_end_, mark.oldest_frame_id) < mark.next_frame_id) {
    CFSNAV_RETURN_IF_ERROR(WriteSegment(buffer, mark, &report));
  }
  // Segments the buffer has overwritten entirely leave the manifest.
  const auto overwritten = [&](const pb::SegmentRef& r) {
    return r.end_seq() <= mark.oldest_seq && r.end_frame_id() <= mark.oldest_frame_id;
  };
  const auto before = segments_.size();
  segments_.erase(std::remove_if(segments_.begin(), segments_.end(), overwritten), segments_.end());
  int keep = options_.keep_manifests;
  if (options_.disk_budget_bytes > 0) {
    int64_t total = 0;
    for (const pb::SegmentRef& r : segments_) total += r.file_bytes();
    while (total > options_.disk_budget_bytes && segments_.size() > 1) {
      total -= segments_.front().file_bytes();
      segments_.erase(segments_.begin());
      report.over_budget = true;
    }
    if (report.over_budget) {
      keep = 1;  // older manifests would keep the dropped segments on disk
      if (!warned_budget_) {
        spdlog::warn("replay.persist_disk_budget_mb: the newest {:.0f} MB of replay are kept on disk, not all of it",
                     static_cast<double>(total) / 1e6);
        warned_budget_ = true;
      }
    }
  }
  report.segments_dropped = static_cast<int>(before + report.segments_written - segments_.size());

  pb::Manifest m;
  m.set_generation(next_generation_);
  m.set_updates(state.updates);
  m.set_frame_bytes(static_cast<uint32_t>(buffer.frame_bytes()));
  m.set_stack_frames(static_cast<uint32_t>(buffer.options().observation.frames));
  m.set_next_frame_id(mark.next_frame_id);
  m.set_inserted(mark.inserted);
  for (const pb::SegmentRef& r : segments_) {
    *m.add_segments() = r;
    report.transitions_on_disk += std::max<int64_t>(0, r.end_seq() - std::max(r.first_seq(), mark.oldest_seq));
  }
  for (const OpenEpisode& e : mark.open_episodes) {
    pb::OpenEpisode* o = m.add_open_episodes();
    o->set_stream(e.stream);
    o->mutable_history()->Add(e.history.begin(), e.history.end());
    o->mutable_vec()->Add(e.vec.begin(), e.vec.end());
  }
  for (const auto& [actor, seq] : state.last_seq) {
    pb::ActorSeq* a = m.add_last_seq();
    a->set_actor_id(actor);
    a->set_seq(seq);
  }
  m.set_limiter_inserts(state.limiter_inserts);
  m.set_limiter_samples(state.limiter_samples);
  m.set_env_steps(state.env_steps);
  m.set_episodes(state.episodes);
  m.set_wall_time_s(state.wall_time_s);
  const std::string path = (fs::path(dir_) / Numbered(kManifestPrefix, next_generation_, kManifestSuffix)).string();
  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(path, EncodeManifest(m)));
  ++next_generation_;
  CollectGarbage(keep, &report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

void ReplayStore::CollectGarbage(int keep, PersistReport* report) {
  const auto manifests = Listed(dir_, kManifestPrefix, kManifestSuffix);
  std::error_code ec;
  std::set<uint64_t> named;
  for (const pb::SegmentRef& r : segments_) named.insert(r.id());
  int64_t disk = 0;
  for (std::size_t i = 0; i < manifests.size(); ++i) {
    if (i + keep < manifests.size()) {
      fs::remove(manifests[i].second, ec);
      continue;
    }
    disk += static_cast<int64_t>(fs::file_size(manifests[i].second, ec));
    if (auto m = ReadManifest(manifests[i].second); m.ok()) {
      for (const pb::SegmentRef& r : m->segments()) named.insert(r.id());
    }
  }
  for (const auto& [id, path] : Listed(dir_, kSegmentPrefix, kSegmentSuffix)) {
    if (!named.contains(id)) {
      fs::remove(path, ec);
    } else {
      disk += static_cast<int64_t>(fs::file_size(path, ec));
    }
  }
  // Temporary files a crash left behind.
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    if (e.path().extension() == ".tmp") fs::remove(e.path(), ec);
  }
  report->disk_bytes = disk;
}

Status VerifyReplayDirectory(const std::string& run_dir) {
  const std::string dir = (fs::path(run_dir) / "replay").string();
  const auto manifests = Listed(dir, kManifestPrefix, kManifestSuffix);
  for (const auto& [n, path] : manifests) {
    auto m = ReadManifest(path);
    if (!m.ok()) {
      if (!fs::exists(path)) continue;  // deleted by a newer commit meanwhile
      return m.status();
    }
    if (n != manifests.back().first) continue;
    for (const pb::SegmentRef& ref : m->segments()) {
      auto chunk = ReadChunk(dir, ref, m->frame_bytes(), static_cast<int>(m->stack_frames()));
      if (chunk.ok()) continue;
      if (chunk.status().code() == StatusCode::kNotFound && !fs::exists(path)) continue;  // superseded meanwhile
      return chunk.status();
    }
  }
  return Status::Ok();
}

}  // namespace cfsnav::learner::replay
