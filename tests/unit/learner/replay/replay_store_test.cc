#include "learner/replay/replay_store.h"

#include <sys/resource.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "learner/replay/replay_files.h"

namespace cfsnav::learner::replay {
namespace {

namespace fs = std::filesystem;
constexpr int kSide = 4, kStack = 3;

ReplayOptions Small(int64_t capacity, int64_t frames = 0) {
  return {.capacity = capacity,
          .frame_capacity = frames,
          .observation = {.frames = kStack, .height = kSide, .width = kSide, .depth_bits = 8}};
}

// Frames, vectors and actions encode (stream, step), so that a restored buffer's samples can be
// checked against what was added.
std::vector<uint8_t> Frame(int stream, int step) {
  return std::vector<uint8_t>(kSide * kSide, static_cast<uint8_t>((stream * 50 + step) % 256));
}
std::vector<float> Vec(int stream, int step) { return {float(stream), float(step), 0, 0, 0, 0}; }

// Adds `steps` steps to each of `streams` streams; episodes of `length` steps.
void AddSteps(ReplayBuffer* buffer, int streams, int from_step, int steps, int length) {
  for (int step = from_step; step < from_step + steps; ++step) {
    for (int s = 0; s < streams; ++s) {
      const int in_episode = step % length;
      if (in_episode == 0) {
        ASSERT_TRUE(buffer->StartEpisode(s, Frame(s, step), Vec(s, step)).ok());
      }
      const std::vector<float> action = {float(s), float(step), 0};
      ASSERT_TRUE(
          buffer->Add(s, action, float(step), in_episode == length - 1, false, Frame(s, step + 1), Vec(s, step + 1))
              .ok());
    }
  }
}

// Every sampled transition is one that was added: its stacks are its own stream's frames.
void ExpectConsistentSamples(const ReplayBuffer& buffer, int n, int length) {
  std::mt19937_64 rng(3);
  auto batch = buffer.Sample(n, &rng);
  ASSERT_TRUE(batch.ok()) << batch.status().message();
  const int px = kSide * kSide;
  for (int i = 0; i < n; ++i) {
    const int stream = static_cast<int>(batch->action(i, 0)), step = static_cast<int>(batch->action(i, 1));
    const int start = step - step % length;
    EXPECT_FLOAT_EQ(batch->vec(i, 1), float(step));
    EXPECT_FLOAT_EQ(batch->next_vec(i, 1), float(step + 1));
    for (int f = 0; f < kStack; ++f) {
      const int obs_step = std::max(start, step - kStack + 1 + f);
      EXPECT_FLOAT_EQ(batch->frames(i, f * px), float((stream * 50 + obs_step) % 256) / 255.0f) << i << " " << f;
    }
    EXPECT_FLOAT_EQ(batch->next_frames(i, (kStack - 1) * px), float((stream * 50 + step + 1) % 256) / 255.0f);
  }
}

class ReplayStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("replay_store_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  ReplayStoreOptions Options(int64_t segment_transitions = 64) {
    return {.run_dir = dir_.string(), .keep_manifests = 2, .segment_transitions = segment_transitions};
  }
  std::vector<fs::path> Segments() const {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir_ / "replay")) {
      if (e.path().extension() == ".seg") out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  fs::path dir_;
};

// The run state a learner at update `u` persists (the rest zero).
RunState AtUpdate(int64_t u) {
  RunState s;
  s.updates = u;
  return s;
}

ReplayChunk Everything(const ReplayBuffer& b) {
  const ReplayMark m = b.Mark();
  ReplayChunk c;
  b.CopyTransitions(m.oldest_seq, m.inserted, &c);
  b.CopyFrames(m.oldest_frame_id, m.next_frame_id, &c);
  return c;
}

TEST_F(ReplayStoreTest, ASegmentRoundTripsThroughItsFile) {
  ReplayBuffer buffer(Small(500));
  AddSteps(&buffer, 3, 0, 40, 15);
  const ReplayChunk chunk = Everything(buffer);
  ASSERT_EQ(chunk.transitions(), 120);
  const std::string bytes = EncodeSegment(SegmentFromChunk(7, buffer.frame_bytes(), kStack, chunk));
  auto segment = DecodeSegment(bytes, "s");
  ASSERT_TRUE(segment.ok()) << segment.status().message();
  EXPECT_EQ(segment->id(), 7u);
  auto back = ChunkFromSegment(*segment, buffer.frame_bytes(), kStack, "s");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->frame_ids, chunk.frame_ids);
  EXPECT_EQ(back->frames, chunk.frames);
  EXPECT_EQ(back->first_seq, chunk.first_seq);
  EXPECT_EQ(back->transition_frame_ids, chunk.transition_frame_ids);
  EXPECT_EQ(back->vec, chunk.vec);
  EXPECT_EQ(back->next_vec, chunk.next_vec);
  EXPECT_EQ(back->action, chunk.action);
  EXPECT_EQ(back->reward, chunk.reward);
  EXPECT_EQ(back->terminal, chunk.terminal);
  // Another shape is refused by name.
  auto other = ChunkFromSegment(*segment, buffer.frame_bytes() * 2, kStack, "s");
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.status().message().find("frame_bytes"), std::string::npos);
}

TEST_F(ReplayStoreTest, ACutAtEveryByteAndAFlipOfEveryByteReadAsCorrupt) {
  ReplayBuffer buffer(Small(100));
  AddSteps(&buffer, 2, 0, 10, 6);
  const std::string segment = EncodeSegment(SegmentFromChunk(1, buffer.frame_bytes(), kStack, Everything(buffer)));
  cfsnav::replay::Manifest m;
  m.set_generation(3);
  m.set_inserted(20);
  m.add_segments()->set_id(1);
  const std::string manifest = EncodeManifest(m);
  for (const auto& [bytes, is_segment] : {std::pair{segment, true}, std::pair{manifest, false}}) {
    const auto decode = [&, is_segment = is_segment](std::string_view b) {
      return is_segment ? DecodeSegment(b, "f").status() : DecodeManifest(b, "f").status();
    };
    ASSERT_TRUE(decode(bytes).ok());
    for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
      const Status s = decode(std::string_view(bytes).substr(0, cut));
      EXPECT_EQ(s.code(), StatusCode::kDataLoss) << "cut at " << cut;
    }
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      std::string flipped = bytes;
      flipped[i] = static_cast<char>(flipped[i] ^ 0x10);
      EXPECT_EQ(decode(flipped).code(), StatusCode::kDataLoss) << "byte " << i;
    }
  }
}

TEST_F(ReplayStoreTest, ARestoredBufferSamplesWhatWasPersistedAndContinuesItsOpenEpisodes) {
  ReplayBuffer before(Small(1000));
  AddSteps(&before, 3, 0, 50, 16);  // 50 % 16 != 0: every stream has an episode open
  ReplayStore store(Options());
  RunState state{.updates = 12,
                 .env_steps = 150,
                 .episodes = 9,
                 .wall_time_s = 3.5,
                 .limiter_inserts = 150,
                 .limiter_samples = 400,
                 .last_seq = {{4, 77}}};
  auto persisted = store.Persist(before, state);
  ASSERT_TRUE(persisted.ok()) << persisted.status().message();
  EXPECT_EQ(persisted->transitions_on_disk, 150);

  ReplayBuffer after(Small(1000));
  ReplayStore reopened(Options());
  auto restored = reopened.Restore(&after);
  ASSERT_TRUE(restored.ok()) << restored.status().message();
  EXPECT_TRUE(restored->problems.empty());
  EXPECT_EQ(restored->transitions, 150);
  EXPECT_EQ(restored->open_episodes, 3);
  EXPECT_EQ(restored->manifest_updates, 12);
  EXPECT_EQ(restored->state.episodes, 9);
  EXPECT_EQ(restored->state.limiter_samples, 400);
  EXPECT_EQ(restored->state.last_seq.at(4), 77u);
  EXPECT_EQ(after.size(), before.size());
  EXPECT_EQ(after.inserted(), before.inserted());
  // The same draws give the same batch, every transition tagged as restored.
  std::mt19937_64 a(5), b(5);
  int restored_count = 0;
  auto x = before.Sample(64, &a), y = after.Sample(64, &b, &restored_count);
  ASSERT_TRUE(x.ok() && y.ok());
  EXPECT_EQ(x->frames, y->frames);
  EXPECT_EQ(x->next_vec, y->next_vec);
  EXPECT_EQ(restored_count, 64);
  // Open episodes go on without a new start; new transitions are not tagged.
  AddSteps(&after, 3, 50, 6, 16);
  EXPECT_EQ(after.size(), 168);
  ExpectConsistentSamples(after, 300, 16);
}

TEST_F(ReplayStoreTest, APersistWritesOnlyWhatChanged) {
  ReplayBuffer buffer(Small(5000));
  ReplayStore store(Options(256));
  AddSteps(&buffer, 4, 0, 500, 20);
  auto first = store.Persist(buffer, {});
  ASSERT_TRUE(first.ok());
  AddSteps(&buffer, 4, 500, 10, 20);
  auto second = store.Persist(buffer, {});
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->segments_written, 1);
  EXPECT_LT(second->bytes_written * 20, first->bytes_written);
  auto third = store.Persist(buffer, {});  // nothing new: no segment
  ASSERT_TRUE(third.ok());
  EXPECT_EQ(third->segments_written, 0);
}

TEST_F(ReplayStoreTest, AsTheBufferWrapsOverwrittenSegmentsAreDeletedAndARestoreIsConsistent) {
  // Capacity 200 transitions, frames 230: both rings wrap many times; frames are overwritten
  // before some of the transitions that name them.
  ReplayBuffer buffer(Small(200, 230));
  ReplayStore store(Options(50));
  std::size_t most_segments = 0;
  for (int round = 0; round < 40; ++round) {
    AddSteps(&buffer, 2, round * 37, 37, 9);
    auto report = store.Persist(buffer, AtUpdate(round));
    ASSERT_TRUE(report.ok()) << report.status().message();
    most_segments = std::max(most_segments, Segments().size());
  }
  // 200 transitions in segments of <= 50, and what two kept manifests still name.
  EXPECT_LE(most_segments, 12u);
  ReplayBuffer after(Small(200, 230));
  ReplayStore reopened(Options(50));
  auto restored = reopened.Restore(&after);
  ASSERT_TRUE(restored.ok()) << restored.status().message();
  EXPECT_EQ(restored->transitions, 200);
  EXPECT_EQ(after.inserted(), buffer.inserted());
  ExpectConsistentSamples(after, 400, 9);
}

TEST_F(ReplayStoreTest, ACorruptSegmentIsNamedAndTheBufferResumesFromTheSegmentsAfterIt) {
  ReplayBuffer buffer(Small(1000));
  ReplayStore store(Options(40));
  AddSteps(&buffer, 2, 0, 100, 10);  // 200 transitions: 5 segments of 40
  ASSERT_TRUE(store.Persist(buffer, {}).ok());
  const auto segments = Segments();
  ASSERT_EQ(segments.size(), 5u);
  {
    std::fstream f(segments[1], std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('\x5a');
  }
  ReplayBuffer after(Small(1000));
  ReplayStore reopened(Options(40));
  auto restored = reopened.Restore(&after);
  ASSERT_TRUE(restored.ok()) << restored.status().message();
  ASSERT_EQ(restored->problems.size(), 1u);
  EXPECT_NE(restored->problems[0].find(segments[1].filename().string()), std::string::npos) << restored->problems[0];
  EXPECT_EQ(restored->transitions, 120);  // segments 3 to 5
  ExpectConsistentSamples(after, 200, 10);
  // A missing one likewise; the next persist commits only what was restored.
  ASSERT_TRUE(reopened.Persist(after, {}).ok());
  EXPECT_TRUE(VerifyReplayDirectory(dir_.string()).ok());
}

TEST_F(ReplayStoreTest, ACorruptNewestManifestFallsBackToTheOneBefore) {
  ReplayBuffer buffer(Small(1000));
  ReplayStore store(Options());
  AddSteps(&buffer, 2, 0, 30, 10);
  ASSERT_TRUE(store.Persist(buffer, AtUpdate(1)).ok());
  AddSteps(&buffer, 2, 30, 30, 10);
  ASSERT_TRUE(store.Persist(buffer, AtUpdate(2)).ok());
  const auto manifests = store.Manifests();
  ASSERT_EQ(manifests.size(), 2u);
  fs::resize_file(manifests.back(), fs::file_size(manifests.back()) - 3);
  EXPECT_EQ(VerifyReplayDirectory(dir_.string()).code(), StatusCode::kDataLoss);
  ReplayBuffer after(Small(1000));
  ReplayStore reopened(Options());
  auto restored = reopened.Restore(&after);
  ASSERT_TRUE(restored.ok()) << restored.status().message();
  EXPECT_EQ(restored->manifest, manifests.front());
  EXPECT_EQ(restored->manifest_updates, 1);
  EXPECT_EQ(restored->transitions, 60);
  ASSERT_EQ(restored->problems.size(), 1u);
  EXPECT_NE(restored->problems[0].find(fs::path(manifests.back()).filename().string()), std::string::npos);
}

TEST_F(ReplayStoreTest, AnotherFrameShapeOrNoReplayStartsEmpty) {
  ReplayBuffer none(Small(100));
  auto nothing = ReplayStore(Options()).Restore(&none);
  EXPECT_EQ(nothing.status().code(), StatusCode::kNotFound);
  ReplayBuffer buffer(Small(100));
  AddSteps(&buffer, 1, 0, 5, 10);
  ASSERT_TRUE(ReplayStore(Options()).Persist(buffer, {}).ok());
  ReplayOptions wider = Small(100);
  wider.observation.width = 8;
  ReplayBuffer other(wider);
  auto refused = ReplayStore(Options()).Restore(&other);
  EXPECT_EQ(refused.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(other.size(), 0);
}

TEST_F(ReplayStoreTest, ADiskBudgetKeepsTheNewestSegmentsThatFit) {
  ReplayBuffer buffer(Small(5000));
  ReplayStoreOptions o = Options(50);
  AddSteps(&buffer, 2, 0, 25, 10);
  const auto one_segment = ReplayStore(Options(50)).Persist(buffer, {});  // 50 transitions
  ASSERT_TRUE(one_segment.ok());
  fs::remove_all(dir_ / "replay");
  o.disk_budget_bytes = one_segment->bytes_written * 3 + one_segment->bytes_written / 2;
  ReplayStore store(o);
  int64_t on_disk = 0;
  for (int round = 1; round < 10; ++round) {
    AddSteps(&buffer, 2, round * 25, 25, 10);
    auto report = store.Persist(buffer, {});
    ASSERT_TRUE(report.ok());
    on_disk = report->transitions_on_disk;
    if (round == 9) {
      EXPECT_TRUE(report->over_budget);
    }
  }
  EXPECT_LE(store.DiskBytes(), o.disk_budget_bytes + 1024);  // and the manifest
  ReplayBuffer after(Small(5000));
  auto restored = ReplayStore(o).Restore(&after);
  ASSERT_TRUE(restored.ok());
  EXPECT_EQ(restored->transitions, on_disk);  // the newest segments, about three
  EXPECT_GE(on_disk, 100);
  EXPECT_EQ(after.inserted(), buffer.inserted());
  ExpectConsistentSamples(after, 200, 10);
}

// The disk fills while a persist writes: RLIMIT_FSIZE makes write() fail part-way (EFBIG, as
// ENOSPC would).
TEST_F(ReplayStoreTest, AFullDiskLeavesTheLastCommitWhole) {
  ReplayBuffer buffer(Small(1000));
  ReplayStore store(Options());
  AddSteps(&buffer, 2, 0, 20, 10);
  ASSERT_TRUE(store.Persist(buffer, AtUpdate(1)).ok());
  AddSteps(&buffer, 2, 20, 20, 10);
  struct rlimit before {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto previous_handler = ::signal(SIGXFSZ, SIG_IGN);  // the write fails instead of killing us
  struct rlimit limited = before;
  limited.rlim_cur = 100;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  auto failed = store.Persist(buffer, AtUpdate(2));
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &before), 0);
  ::signal(SIGXFSZ, previous_handler);
  EXPECT_EQ(failed.status().code(), StatusCode::kResourceExhausted);
  EXPECT_TRUE(VerifyReplayDirectory(dir_.string()).ok());
  ReplayBuffer during(Small(1000));
  auto old = ReplayStore(Options()).Restore(&during);
  ASSERT_TRUE(old.ok());
  EXPECT_EQ(old->transitions, 40);
  // Once there is room again the next persist commits everything.
  ASSERT_TRUE(store.Persist(buffer, AtUpdate(3)).ok());
  ReplayBuffer after(Small(1000));
  auto restored = ReplayStore(Options()).Restore(&after);
  ASSERT_TRUE(restored.ok());
  EXPECT_EQ(restored->transitions, 80);
}

// Persists run beside ingest and sampling (the learner's three threads); every commit restores to
// a consistent buffer.
TEST_F(ReplayStoreTest, PersistsWhileIngestAndSamplingGoOnRestoreConsistently) {
  ReplayBuffer buffer(Small(400, 480));
  AddSteps(&buffer, 2, 0, 20, 12);
  std::atomic<bool> done{false};
  std::thread ingest([&] {
    AddSteps(&buffer, 2, 20, 4000, 12);
    done = true;
  });
  std::thread sampler([&] {
    std::mt19937_64 rng(9);
    while (!done) ASSERT_TRUE(buffer.Sample(16, &rng).ok());
  });
  ReplayStore store(Options(100));
  int persists = 0;
  while (!done) {
    ASSERT_TRUE(store.Persist(buffer, AtUpdate(persists++)).ok());
  }
  ingest.join();
  sampler.join();
  ASSERT_TRUE(store.Persist(buffer, AtUpdate(persists)).ok());
  ReplayBuffer after(Small(400, 480));
  auto restored = ReplayStore(Options(100)).Restore(&after);
  ASSERT_TRUE(restored.ok()) << restored.status().message();
  EXPECT_EQ(restored->transitions, 400);
  EXPECT_EQ(after.inserted(), buffer.inserted());
  ExpectConsistentSamples(after, 400, 12);
}

}  // namespace
}  // namespace cfsnav::learner::replay
