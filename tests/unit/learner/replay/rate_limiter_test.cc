#include "learner/replay/rate_limiter.h"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace cfsnav::learner::replay {
namespace {

using namespace std::chrono_literals;

RateLimiterOptions Options() { return {.samples_per_insert = 4, .min_size_to_sample = 10, .error_buffer = 8}; }

TEST(RateLimiterTest, InsertsFreelyUntilTheMinimumSizeAndSamplesWaitForIt) {
  RateLimiter limiter(Options());
  EXPECT_FALSE(limiter.CanSample(1));
  EXPECT_EQ(limiter.AwaitAndSample(1, 1ms).code(), StatusCode::kDeadlineExceeded);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(limiter.AwaitAndInsert(1, 1ms).ok());
  EXPECT_TRUE(limiter.CanSample(1));
}

TEST(RateLimiterTest, KeepsTheSamplesPerInsertRatioWithinTheErrorBuffer) {
  RateLimiter limiter(Options());                     // min_diff 32, max_diff 48
  ASSERT_TRUE(limiter.AwaitAndInsert(10, 1ms).ok());  // diff 40
  // Samples may take diff down to min_diff = 32.
  ASSERT_TRUE(limiter.AwaitAndSample(8, 1ms).ok());
  EXPECT_FALSE(limiter.CanSample(1));
  EXPECT_EQ(limiter.AwaitAndSample(1, 1ms).code(), StatusCode::kDeadlineExceeded);
  // Inserts may raise diff up to max_diff = 48: four more (diff 32 + 16).
  ASSERT_TRUE(limiter.AwaitAndInsert(4, 1ms).ok());
  EXPECT_FALSE(limiter.CanInsert(1));
  EXPECT_EQ(limiter.AwaitAndInsert(1, 1ms).code(), StatusCode::kDeadlineExceeded);
  // Sampling makes room for inserting again.
  ASSERT_TRUE(limiter.AwaitAndSample(4, 1ms).ok());
  EXPECT_TRUE(limiter.CanInsert(1));
  EXPECT_EQ(limiter.inserts(), 14);
  EXPECT_EQ(limiter.samples(), 12);
}

// Whatever counters were persisted, a restored limiter lets an insert and a sample of a batch
// through at once (reverb #103: a restored limiter blocked every insert), and keeps the ratio
// from there.
TEST(RateLimiterTest, ARestoredLimiterCanNeitherBlockInsertsNorSamplesForGood) {
  const RateLimiterOptions o{.samples_per_insert = 4, .min_size_to_sample = 10, .error_buffer = 40};
  const int64_t batch = 8;
  struct Saved {
    const char* what;
    int64_t inserts, samples;
  };
  for (const Saved saved : {Saved{"samples far behind (inserts would block)", 100000, 0},
                            Saved{"samples far ahead (sampling would block)", 100, 1000000},
                            Saved{"in range", 500, 1960}, Saved{"zeros", 0, 0}}) {
    RateLimiter limiter(o);
    limiter.Restore(/*held=*/300, saved.inserts, saved.samples, batch);
    EXPECT_TRUE(limiter.CanInsert(1)) << saved.what;
    EXPECT_TRUE(limiter.CanSample(batch)) << saved.what;
    EXPECT_EQ(limiter.inserts(), 300) << saved.what;
    // And it goes on as a limiter: samples and inserts in the ratio never stall.
    for (int i = 0; i < 100; ++i) {
      ASSERT_TRUE(limiter.AwaitAndSample(batch, 1ms).ok()) << saved.what << " at " << i;
      ASSERT_TRUE(limiter.AwaitAndInsert(2, 1ms).ok()) << saved.what << " at " << i;
    }
  }
  // The saved deviation is kept where it leaves room for both.
  RateLimiter in_range(o);
  in_range.Restore(300, 500, 1960, batch);  // saved diff 40 = spi * min_size: the middle
  EXPECT_EQ(in_range.inserts() * 4 - in_range.samples(), 40);
}

TEST(RateLimiterTest, ARestoredBufferBelowTheMinimumRefillsItFirst) {
  RateLimiter limiter(Options());
  limiter.Restore(/*held=*/4, 1000, 100, 8);
  EXPECT_FALSE(limiter.CanSample(1));
  ASSERT_TRUE(limiter.AwaitAndInsert(6, 1ms).ok());
  EXPECT_TRUE(limiter.CanSample(1));
}

TEST(RateLimiterTest, ASampleWaitingForDataProceedsWhenItArrives) {
  RateLimiter limiter(Options());
  ASSERT_TRUE(limiter.AwaitAndInsert(10, 1ms).ok());
  ASSERT_TRUE(limiter.AwaitAndSample(8, 1ms).ok());  // now blocked
  std::atomic<bool> done{false};
  Status result;
  std::thread sampler([&] {
    result = limiter.AwaitAndSample(4, 10s);
    done = true;
  });
  ASSERT_TRUE(limiter.AwaitAndInsert(1, 1ms).ok());  // diff 36: four samples fit
  sampler.join();
  EXPECT_TRUE(done);
  EXPECT_TRUE(result.ok()) << result.message();
}

TEST(RateLimiterTest, CloseWakesEveryWaiter) {
  RateLimiter limiter(Options());
  ASSERT_TRUE(limiter.AwaitAndInsert(10, 1ms).ok());
  ASSERT_TRUE(limiter.AwaitAndInsert(2, 1ms).ok());  // diff 48 = max_diff: inserts block
  ASSERT_FALSE(limiter.CanInsert(1));
  RateLimiter empty(Options());  // samples block
  Status insert_result, sample_result;
  std::thread inserter([&] { insert_result = limiter.AwaitAndInsert(1, 60s); });
  std::thread sampler([&] { sample_result = empty.AwaitAndSample(1, 60s); });
  limiter.Close();
  empty.Close();
  inserter.join();
  sampler.join();
  EXPECT_EQ(insert_result.code(), StatusCode::kCancelled);
  EXPECT_EQ(sample_result.code(), StatusCode::kCancelled);
  EXPECT_EQ(limiter.AwaitAndInsert(1, 1ms).code(), StatusCode::kCancelled);
}

// Four inserter and two sampler threads; the ratio holds at the end, and every item is
// counted once.
TEST(RateLimiterTest, ManyThreadsKeepTheRatioAndTheCounts) {
  const RateLimiterOptions o{.samples_per_insert = 2, .min_size_to_sample = 50, .error_buffer = 64};
  RateLimiter limiter(o);
  constexpr int kInserters = 4, kInsertsEach = 2000, kSamplers = 2;
  std::atomic<int64_t> inserted{0}, sampled{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kInserters; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < kInsertsEach; ++i) {
        if (!limiter.AwaitAndInsert(1, 10s).ok()) return;
        ++inserted;
      }
    });
  }
  const int64_t total_samples = static_cast<int64_t>(kInserters * kInsertsEach * o.samples_per_insert) - 150;
  for (int t = 0; t < kSamplers; ++t) {
    threads.emplace_back([&] {
      while (true) {
        const int64_t next = sampled.fetch_add(4) + 4;
        if (next > total_samples) return;
        if (!limiter.AwaitAndSample(4, 10s).ok()) return;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(limiter.inserts(), kInserters * kInsertsEach);
  EXPECT_EQ(inserted.load(), kInserters * kInsertsEach);
  const double diff =
      static_cast<double>(limiter.inserts()) * o.samples_per_insert - static_cast<double>(limiter.samples());
  EXPECT_GE(diff, o.samples_per_insert * o.min_size_to_sample - o.error_buffer);
  EXPECT_LE(diff, o.samples_per_insert * o.min_size_to_sample + o.error_buffer + 4);
}

}  // namespace
}  // namespace cfsnav::learner::replay
