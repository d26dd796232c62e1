// Fuzzes what a learner does with its replay files when it restarts. The first byte picks what
// the rest is:
//   0: a segment file as found on disk: DecodeSegment, ChunkFromSegment, into a small buffer;
//   1: a Segment message in a valid envelope (a whole file we did not write): the column checks;
//   2: a manifest file as found on disk: DecodeManifest;
//   3: Manifest fields merged into a valid manifest of one valid segment, restored by a
//      ReplayStore from a directory holding both (open episodes, counters, segment references).
// Properties: no crash, leak or hang; whatever was accepted can be sampled.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "learner/replay/replay_files.h"
#include "learner/replay/replay_store.h"

namespace {

namespace fs = std::filesystem;
using namespace cfsnav::learner::replay;

ReplayOptions Options() {
  return {.capacity = 64, .frame_capacity = 80, .observation = {.frames = 2, .height = 4, .width = 4, .depth_bits = 8}};
}

void SampleWhatIsThere(const ReplayBuffer& buffer) {
  if (buffer.size() == 0) return;
  std::mt19937_64 rng(1);
  (void)buffer.Sample(4, &rng);
}

void RestoreSegment(const cfsnav::replay::Segment& segment) {
  ReplayBuffer buffer(Options());
  auto chunk = ChunkFromSegment(segment, buffer.frame_bytes(), 2, "<fuzz>");
  if (!chunk.ok() || !buffer.RestoreChunk(*chunk).ok()) return;
  SampleWhatIsThere(buffer);
}

// A directory with one valid segment and its manifest, written once.
struct Fixture {
  fs::path dir = fs::temp_directory_path() / ("replay_fuzz_" + std::to_string(::getpid()));
  cfsnav::replay::Manifest manifest;
  Fixture() {
    fs::remove_all(dir);
    ReplayBuffer buffer(Options());
    const std::vector<uint8_t> frame(16, 7);
    const std::vector<float> vec(6, 0.5f), action = {0.1f, 0.2f, 0.3f};
    for (int s = 0; s < 2; ++s) {
      if (!buffer.StartEpisode(s, frame, vec).ok()) std::abort();
      for (int i = 0; i < 5; ++i) {
        if (!buffer.Add(s, action, 1.0f, false, false, frame, vec).ok()) std::abort();
      }
    }
    ReplayStore store({.run_dir = dir.string()});
    if (!store.Persist(buffer, {.updates = 1}).ok()) std::abort();
    const auto manifests = store.Manifests();
    std::ifstream in(manifests.back(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto m = DecodeManifest(bytes, "fixture");
    if (!m.ok()) std::abort();
    manifest = *m;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static Fixture* fixture = new Fixture();  // lives for the process
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 4) {
    case 0: {
      auto segment = DecodeSegment(rest, "<fuzz>");
      if (segment.ok()) RestoreSegment(*segment);
      break;
    }
    case 1: {
      cfsnav::replay::Segment segment;
      if (!segment.ParseFromString(rest)) return 0;
      auto back = DecodeSegment(EncodeSegment(segment), "<fuzz>");
      if (!back.ok()) std::abort();  // a file we sealed must read back
      RestoreSegment(*back);
      break;
    }
    case 2:
      (void)DecodeManifest(rest, "<fuzz>");
      break;
    default: {
      cfsnav::replay::Manifest m = fixture->manifest;
      if (!m.MergeFromString(rest)) return 0;
      m.set_generation(fixture->manifest.generation());
      const fs::path path = fixture->dir / "replay" / "manifest-000000000001.man";
      {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out << EncodeManifest(m);
      }
      ReplayBuffer buffer(Options());
      ReplayStore store({.run_dir = fixture->dir.string()});
      if (store.Restore(&buffer).ok()) SampleWhatIsThere(buffer);
    }
  }
  return 0;
}
