#include "learner/replay/replay_buffer.h"

#include <atomic>
#include <set>
#include <thread>

#include <gtest/gtest.h>

namespace cfsnav::learner::replay {
namespace {

constexpr int kSide = 4;

ReplayOptions Small(int64_t capacity, int64_t frames = 0) {
  return {.capacity = capacity,
          .frame_capacity = frames,
          .observation = {.frames = 3, .height = kSide, .width = kSide, .depth_bits = 8}};
}

// A frame whose every pixel encodes (stream, step): the property tests read it back.
std::vector<uint8_t> Frame(int stream, int step) {
  return std::vector<uint8_t>(kSide * kSide, static_cast<uint8_t>((stream * 50 + step) % 256));
}

float Pixel(int stream, int step) { return static_cast<float>((stream * 50 + step) % 256) / 255.0f; }

std::vector<float> Vec(int stream, int step) { return {float(stream), float(step), 0, 0, 0, 0}; }

// Runs `episodes` episodes of `length` steps on each stream, interleaved step by step.
void Fill(ReplayBuffer* buffer, int streams, int episodes, int length) {
  for (int e = 0; e < episodes; ++e) {
    for (int s = 0; s < streams; ++s) ASSERT_TRUE(buffer->StartEpisode(s, Frame(s, 0), Vec(s, 0)).ok());
    for (int step = 1; step <= length; ++step) {
      for (int s = 0; s < streams; ++s) {
        const std::vector<float> action = {float(s), float(step), 0};
        ASSERT_TRUE(buffer->Add(s, action, float(step), step == length, false, Frame(s, step), Vec(s, step)).ok());
      }
    }
  }
}

// Property: every sampled transition's stacks are the frames of its own stream, in order,
// with the episode's first frame repeated before it; next stack = stack shifted by one.
TEST(ReplayBufferTest, SampledStacksAreRebuiltFromTheirOwnStreamInOrder) {
  ReplayBuffer buffer(Small(1000));
  Fill(&buffer, 5, 3, 12);
  std::mt19937_64 rng(1);
  const auto batch = buffer.Sample(500, &rng);
  ASSERT_TRUE(batch.ok());
  const int px = kSide * kSide;
  for (int i = 0; i < 500; ++i) {
    const int stream = static_cast<int>(batch->action(i, 0)), step = static_cast<int>(batch->action(i, 1));
    for (int f = 0; f < 3; ++f) {
      const int obs_step = std::max(0, step - 3 + f), next_step = std::max(0, step - 2 + f);
      EXPECT_FLOAT_EQ(batch->frames(i, f * px), Pixel(stream, obs_step)) << "obs frame " << f;
      EXPECT_FLOAT_EQ(batch->next_frames(i, f * px + px - 1), Pixel(stream, next_step)) << "next frame " << f;
    }
    EXPECT_FLOAT_EQ(batch->vec(i, 1), float(step - 1));
    EXPECT_FLOAT_EQ(batch->next_vec(i, 1), float(step));
    EXPECT_FLOAT_EQ(batch->reward(i, 0), float(step));
    EXPECT_FLOAT_EQ(batch->not_done(i, 0), step == 12 ? 0.0f : 1.0f);
  }
}

TEST(ReplayBufferTest, EvictsTheOldestAndNeverReturnsOverwrittenFrames) {
  // The 200 newest transitions reference ~222 frames (interleaved streams, stacks reaching 3
  // steps back, episode starts); with 205 slots the oldest ones lose frames and must never
  // come back.
  ReplayBuffer buffer(Small(200, 205));
  Fill(&buffer, 4, 10, 20);  // 800 transitions through a buffer of 200
  EXPECT_EQ(buffer.size(), 200);
  EXPECT_EQ(buffer.inserted(), 800);
  std::mt19937_64 rng(2);
  const auto batch = buffer.Sample(300, &rng);
  ASSERT_TRUE(batch.ok()) << batch.status().message();
  const int px = kSide * kSide;
  for (int i = 0; i < 300; ++i) {
    const int stream = static_cast<int>(batch->action(i, 0)), step = static_cast<int>(batch->action(i, 1));
    for (int f = 0; f < 3; ++f) {  // every frame of both stacks intact and its own
      EXPECT_FLOAT_EQ(batch->frames(i, f * px), Pixel(stream, std::max(0, step - 3 + f)));
      EXPECT_FLOAT_EQ(batch->next_frames(i, f * px), Pixel(stream, std::max(0, step - 2 + f)));
    }
  }
}

TEST(ReplayBufferTest, UniformOverWhatItHolds) {
  ReplayBuffer buffer(Small(100));
  Fill(&buffer, 1, 1, 100);
  std::mt19937_64 rng(3);
  std::vector<int> counts(101, 0);
  constexpr int kDraws = 100000;
  const auto batch = buffer.Sample(kDraws, &rng);
  ASSERT_TRUE(batch.ok());
  for (int i = 0; i < kDraws; ++i) ++counts[static_cast<int>(batch->action(i, 1))];
  // 1000 expected per step; 5 standard deviations (sqrt(990) ~ 31.5) as the tolerance.
  for (int step = 1; step <= 100; ++step) EXPECT_NEAR(counts[step], 1000, 160) << step;
}

// 16-bit frames are kept as the wire's little-endian byte pairs and decoded when sampled; the
// memory is one byte a pixel at 8 bits, two at 16.
TEST(ReplayBufferTest, SixteenBitFramesAreLittleEndianAndEightBitOnesTakeOneByte) {
  ReplayOptions o{
      .capacity = 4, .frame_capacity = 8, .observation = {.frames = 1, .height = 1, .width = 2, .depth_bits = 16}};
  ReplayBuffer buffer(o);
  const std::vector<uint8_t> first = {0x34, 0x12, 0xff, 0xff}, next = {0x00, 0x80, 0x01, 0x00};
  ASSERT_TRUE(buffer.StartEpisode(0, first, Vec(0, 0)).ok());
  const std::vector<float> action = {0, 0, 0};
  ASSERT_TRUE(buffer.Add(0, action, 0, true, false, next, Vec(0, 1)).ok());
  std::mt19937_64 rng(3);
  const auto batch = buffer.Sample(1, &rng);
  ASSERT_TRUE(batch.ok());
  EXPECT_FLOAT_EQ(batch->frames(0, 0), 0x1234 / 65535.0f);
  EXPECT_FLOAT_EQ(batch->frames(0, 1), 1.0f);
  EXPECT_FLOAT_EQ(batch->next_frames(0, 0), 0x8000 / 65535.0f);
  EXPECT_FLOAT_EQ(batch->next_frames(0, 1), 1 / 65535.0f);
  EXPECT_EQ(buffer.StartEpisode(1, std::vector<uint8_t>(2), Vec(1, 0)).code(),
            StatusCode::kInvalidArgument);  // 8-bit size
  ReplayOptions eight = o;
  eight.observation.depth_bits = 8;
  EXPECT_EQ(ReplayBuffer::BytesAtCapacity(o) - ReplayBuffer::BytesAtCapacity(eight), 8 * 2);  // 8 frames x 2 pixels
}

TEST(ReplayBufferTest, BadInputIsRefused) {
  ReplayBuffer buffer(Small(10));
  const std::vector<float> action = {0, 0, 0};
  EXPECT_EQ(buffer.Add(7, action, 0, false, false, Frame(7, 1), Vec(7, 1)).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(buffer.StartEpisode(7, std::vector<uint8_t>(3), Vec(7, 0)).code(), StatusCode::kInvalidArgument);
  std::mt19937_64 rng(4);
  EXPECT_EQ(buffer.Sample(1, &rng).status().code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(buffer.StartEpisode(7, Frame(7, 0), Vec(7, 0)).ok());
  ASSERT_TRUE(buffer.Add(7, action, 0, true, false, Frame(7, 1), Vec(7, 1)).ok());
  // The episode ended: another step needs a new start.
  EXPECT_EQ(buffer.Add(7, action, 0, false, false, Frame(7, 2), Vec(7, 2)).code(), StatusCode::kFailedPrecondition);
}

TEST(ReplayBufferTest, ConcurrentAddsAndSamplesKeepEveryTransition) {
  ReplayBuffer buffer(Small(100000));
  constexpr int kStreams = 4, kSteps = 2000;
  std::atomic<bool> adding{true};
  std::vector<std::thread> writers;
  for (int s = 0; s < kStreams; ++s) {
    writers.emplace_back([&, s] {
      ASSERT_TRUE(buffer.StartEpisode(s, Frame(s, 0), Vec(s, 0)).ok());
      for (int step = 1; step <= kSteps; ++step) {
        const std::vector<float> action = {float(s), float(step), 0};
        ASSERT_TRUE(buffer.Add(s, action, 0, false, false, Frame(s, step), Vec(s, step)).ok());
      }
    });
  }
  std::thread reader([&] {
    std::mt19937_64 rng(5);
    while (adding) {
      if (buffer.size() == 0) continue;
      const auto b = buffer.Sample(16, &rng);
      ASSERT_TRUE(b.ok());
      for (int i = 0; i < 16; ++i) {
        const int stream = static_cast<int>(b->action(i, 0)), step = static_cast<int>(b->action(i, 1));
        ASSERT_FLOAT_EQ(b->next_frames(i, 2 * kSide * kSide), Pixel(stream, step));
      }
    }
  });
  for (auto& w : writers) w.join();
  adding = false;
  reader.join();
  EXPECT_EQ(buffer.inserted(), kStreams * kSteps);
}

}  // namespace
}  // namespace cfsnav::learner::replay
