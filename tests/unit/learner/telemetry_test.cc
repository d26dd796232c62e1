#include "learner/telemetry.h"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <thread>
#include <vector>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "common/dds/wire.h"
#include "tests/fuzz/actor_status_input.h"

namespace cfsnav::learner {
namespace {

using namespace std::chrono_literals;

constexpr uint64_t kLearner = 0xabcdef;  // this learner's incarnation

TelemetryOptions Options(std::chrono::milliseconds actor_timeout, int64_t replay_capacity) {
  return {.actor_timeout = actor_timeout, .replay_capacity = replay_capacity, .learner_incarnation = kLearner};
}

dds::ActorStatusMsg Status(uint32_t id, uint64_t version) {
  dds::ActorStatusMsg s;
  s.actor_id = id;
  s.host = "host-" + std::to_string(id);
  s.policy_version = version;
  return s;
}

ReportValues Values(int64_t update) {
  ReportValues v;
  v.update = update;
  v.env_steps = static_cast<uint64_t>(update) * 8;
  return v;
}

metrics::MetricsRecord Record(int64_t update) {
  metrics::MetricsRecord r;
  r.Set("update", static_cast<double>(update));
  return r;
}

std::string Line(int64_t update) { return "{\"update\":" + std::to_string(update) + "}"; }

TEST(TelemetryTest, ActorsAreLiveUntilTheyGoSilentForTheTimeout) {
  Telemetry t(Options(200ms, 1000));
  ASSERT_TRUE(t.OnActorStatus(Status(0, 3)).ok());
  ASSERT_TRUE(t.OnActorStatus(Status(1, 4)).ok());
  EXPECT_EQ(t.LiveActors(), 2);
  EXPECT_EQ(t.Actors().at(1).policy_version, 4u);
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(t.OnActorStatus(Status(1, 5)).ok());
  EXPECT_EQ(t.LiveActors(), 1);
  EXPECT_EQ(t.Actors().size(), 2u);  // the lost one is still listed
  const std::string status = t.StatusJson();
  EXPECT_NE(status.find("\"state\":\"lost\""), std::string::npos) << status;
  EXPECT_NE(status.find("\"state\":\"live\""), std::string::npos) << status;
}

TEST(TelemetryTest, TheStatusSaysWhichActorsActOnThisLearnersPolicy) {
  Telemetry t(Options(1s, 1000));
  dds::ActorStatusMsg current = Status(0, 3), stale = Status(1, 40);
  current.policy_incarnation = kLearner;
  stale.policy_incarnation = 0x123;  // still on the learner before a restart
  ASSERT_TRUE(t.OnActorStatus(current).ok());
  ASSERT_TRUE(t.OnActorStatus(stale).ok());
  const std::string status = t.StatusJson();
  EXPECT_NE(status.find("\"learner_incarnation\":\"0000000000abcdef\""), std::string::npos) << status;
  EXPECT_NE(status.find("\"policy_incarnation\":\"0000000000abcdef\",\"policy_of_this_learner\":true"),
            std::string::npos)
      << status;
  EXPECT_NE(status.find("\"policy_incarnation\":\"0000000000000123\",\"policy_of_this_learner\":false"),
            std::string::npos)
      << status;
}

TEST(TelemetryTest, AStatusWithANonFiniteOrOutOfRangeFieldIsRefusedAndCounted) {
  Telemetry t(Options(1s, 1000));
  dds::ActorStatusMsg nan = Status(0, 3);
  nan.success_rate = std::nan("");
  const cfsnav::Status refused = t.OnActorStatus(nan);
  EXPECT_EQ(refused.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(refused.message().find("actor status of actor 0: success_rate = nan is not in [0, 1]"), std::string::npos)
      << refused.message();
  dds::ActorStatusMsg long_host = Status(1, 3);
  long_host.host = std::string(254, 'h');
  EXPECT_FALSE(t.OnActorStatus(long_host).ok());
  EXPECT_TRUE(t.Actors().empty());
  EXPECT_NE(t.registry().Text().find("cfsnav_actor_status_refused_total 2"), std::string::npos) << t.registry().Text();
}

// A sender alternating the largest count a status may carry with a "restart" to 0 adds 2^53
// every second status: the run's total saturates instead of overflowing (actor_status_fuzz
// found it; tests/fuzz/regressions/actor_status_fuzz/episodes_overflow).
TEST(TelemetryTest, TheEpisodeTotalSaturatesUnderHugeCounts) {
  Telemetry t(Options(1s, 1000));
  dds::ActorStatusMsg s = Status(0, 1);
  for (int k = 0; k < 2100; ++k) {
    s.episodes = k % 2 == 0 ? dds::kMaxStatusCount : 0;
    ASSERT_TRUE(t.OnActorStatus(s).ok());
  }
  EXPECT_EQ(t.EpisodesTotal(), std::numeric_limits<int64_t>::max());
  s.episodes = dds::kMaxStatusCount + 1;
  EXPECT_FALSE(t.OnActorStatus(s).ok());
}

// Statuses under ever new ids (a rogue sender, or actors restarted with new ids for days): the
// table keeps the max_actors most recently heard, and their gauges alone; an actor silent past
// forget_after is dropped with its gauges.
TEST(TelemetryTest, TheActorTableIsCappedAndForgetsTheSilent) {
  TelemetryOptions o = Options(50ms, 1000);
  o.max_actors = 3;
  o.forget_after = 200ms;
  Telemetry t(o);
  for (uint32_t id = 0; id < 10; ++id) ASSERT_TRUE(t.OnActorStatus(Status(id, 1)).ok());
  auto actors = t.Actors();
  ASSERT_EQ(actors.size(), 3u);
  EXPECT_TRUE(actors.count(7) && actors.count(8) && actors.count(9));
  t.RefreshActorGauges();
  const std::string gauges = t.registry().Text();
  EXPECT_NE(gauges.find("cfsnav_actor_live{actor=\"9\"}"), std::string::npos) << gauges;
  EXPECT_EQ(gauges.find("cfsnav_actor_live{actor=\"0\"}"), std::string::npos) << gauges;
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(t.OnActorStatus(Status(9, 2)).ok());  // 7 and 8 have been silent past forget_after
  actors = t.Actors();
  EXPECT_EQ(actors.size(), 1u);
  EXPECT_TRUE(actors.count(9));
  t.RefreshActorGauges();
  EXPECT_EQ(t.registry().Text().find("cfsnav_actor_live{actor=\"7\"}"), std::string::npos);
}

// /api/status parses as JSON for every input of actor_status_fuzz's corpus (and its
// regressions, once it has any), read the way the fuzzer reads them.
TEST(TelemetryTest, TheStatusPageIsValidJsonForEveryFileOfTheFuzzersCorpus) {
  int files = 0;
  for (const char* dir : {"tests/fuzz/corpus/actor_status_fuzz", "tests/fuzz/regressions/actor_status_fuzz"}) {
    if (!std::filesystem::exists(dir)) continue;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      std::ifstream in(e.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      Telemetry t(Options(1s, 1000));
      for (const dds::ActorStatusMsg& s :
           fuzz::ActorStatusesFromBytes(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size())) {
        (void)t.OnActorStatus(s);
      }
      google::protobuf::Struct parsed;
      const std::string json = t.StatusJson();
      EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &parsed).ok()) << e.path() << "\n" << json;
      ++files;
    }
  }
  EXPECT_GE(files, 5);
}

// The run's episode total: each actor's count as it grows; an actor that restarts counts from 0
// again without taking the total back; in a resumed run, an actor's first status only marks
// where its count starts.
TEST(TelemetryTest, EpisodesAreARunTotalThroughActorRestartsAndResumes) {
  const auto with_episodes = [](uint32_t id, uint64_t episodes) {
    dds::ActorStatusMsg s = Status(id, 1);
    s.episodes = episodes;
    return s;
  };
  Telemetry fresh(Options(1s, 100));
  ASSERT_TRUE(fresh.OnActorStatus(with_episodes(0, 4)).ok());
  ASSERT_TRUE(fresh.OnActorStatus(with_episodes(1, 2)).ok());
  ASSERT_TRUE(fresh.OnActorStatus(with_episodes(0, 7)).ok());  // +3
  ASSERT_TRUE(fresh.OnActorStatus(with_episodes(1, 1)).ok());  // restarted: +1
  ASSERT_TRUE(fresh.OnActorStatus(with_episodes(1, 3)).ok());  // +2
  EXPECT_EQ(fresh.EpisodesTotal(), 4 + 2 + 3 + 1 + 2);
  Telemetry resumed(Options(1s, 100));
  resumed.ResumeEpisodes(50);
  ASSERT_TRUE(resumed.OnActorStatus(with_episodes(0, 9)).ok());   // counted before the restart
  ASSERT_TRUE(resumed.OnActorStatus(with_episodes(0, 12)).ok());  // +3
  EXPECT_EQ(resumed.EpisodesTotal(), 53);
}

TEST(TelemetryTest, HistoryKeepsTheLast2000LinesAndFiltersBySince) {
  Telemetry t(Options(1s, 1000));
  for (int64_t u = 1; u <= 2500; ++u) t.OnReport(Record(u), Values(u));
  const std::string all = t.HistoryJson(0);
  EXPECT_EQ(all.find(Line(500)), std::string::npos);  // dropped
  EXPECT_NE(all.find(Line(501)), std::string::npos);
  std::string expected = "[";  // appended, not "[" + string&&: GCC 12 -Wrestrict false positive
  expected.append(Line(2499)).append(",").append(Line(2500)).append("]");
  EXPECT_EQ(t.HistoryJson(2498), expected);
}

TEST(TelemetryTest, MaskLinesKeepTheLast1000ApartFromTheMetricsHistory) {
  Telemetry t(Options(1s, 1000));
  for (int64_t u = 100; u <= 120000; u += 100) t.OnMasks(u, Record(u));
  const std::string all = t.MaskHistoryJson(-1);
  EXPECT_EQ(all.find(Line(20000)), std::string::npos);  // dropped: 1200 lines written
  EXPECT_NE(all.find(Line(20100)), std::string::npos);
  std::string expected = "[";
  expected.append(Line(120000)).append("]");
  EXPECT_EQ(t.MaskHistoryJson(119900), expected);
  EXPECT_EQ(t.HistoryJson(-1), "[]");
}

// A NaN loss is a null in the history and the status, which stay valid JSON for the dashboard
// (protobuf's strict JSON parser reads them).
TEST(TelemetryTest, ANaNLossLeavesTheHistoryAndTheStatusValidJson) {
  Telemetry t(Options(1s, 1000));
  metrics::MetricsRecord diverged = Record(1);
  diverged.Set("critic_loss", std::nan(""));
  t.OnReport(diverged, Values(1));
  t.OnReport(Record(2), Values(2));
  const std::string history = t.HistoryJson(0);
  google::protobuf::ListValue lines;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(history, &lines).ok()) << history;
  ASSERT_EQ(lines.values_size(), 2) << history;
  // The null, read from the text: looking it up in the parsed Struct crashed the TSan tree (a SEGV
  // in protobuf's Map code inlined from its headers, beside Debian's uninstrumented library).
  EXPECT_NE(history.find("\"critic_loss\":null"), std::string::npos) << history;
  google::protobuf::Struct status;
  t.OnReport(diverged, Values(3));
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(t.StatusJson(), &status).ok()) << t.StatusJson();
}

// A metrics line with the newest validation (the learner copies it from eval.jsonl) sets the
// validation and best-checkpoint gauges; a line without one leaves them as they were.
TEST(TelemetryTest, TheNewestValidationIsExportedOnMetrics) {
  Telemetry t(Options(1s, 1000));
  metrics::MetricsRecord r = Record(2000);
  r.Set("validation_update", 2000);
  r.Set("validation_success_rate", 0.875);
  r.Set("validation_spl", 0.75);
  r.Set("best_update", 1000);
  r.Set("best_success_rate", 0.9);
  t.OnReport(r, Values(2000));
  t.OnReport(Record(2010), Values(2010));
  const std::string text = t.registry().Text();
  for (const char* line :
       {"cfsnav_validation_update 2000", "cfsnav_validation_success_rate 0.875", "cfsnav_validation_spl 0.75",
        "cfsnav_best_checkpoint_update 1000", "cfsnav_best_validation_success_rate 0.9"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  }
}

// The trainer thread reports while HTTP threads read: every reader sees whole lines, counts only
// grow, and nothing races (the TSan tree runs this: label concurrency).
TEST(TelemetryTest, ReportsAndReadsFromSeveralThreadsAtOnce) {
  Telemetry t(Options(1s, 1000));
  constexpr int64_t kReports = 3000;
  std::atomic<bool> done{false};
  std::thread trainer([&] {
    for (int64_t u = 1; u <= kReports; ++u) {
      ASSERT_TRUE(t.OnActorStatus(Status(static_cast<uint32_t>(u % 4), static_cast<uint64_t>(u))).ok());
      t.OnUpdate(0.001);
      t.OnReport(Record(u), Values(u));
    }
    done = true;
  });
  std::vector<std::thread> readers;
  std::atomic<int> bad{0};
  for (int r = 0; r < 3; ++r) {
    readers.emplace_back([&] {
      while (!done) {
        const std::string h = t.HistoryJson(kReports - 10);
        if (h.front() != '[' || h.back() != ']') ++bad;
        if (t.StatusJson().find("\"actors\"") == std::string::npos) ++bad;
        t.RefreshActorGauges();
        if (t.registry().Text().find("cfsnav_update_seconds") == std::string::npos) ++bad;
        (void)t.Actors();
      }
    });
  }
  trainer.join();
  for (std::thread& r : readers) r.join();
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(t.LiveActors(), 4);
  EXPECT_NE(t.HistoryJson(kReports - 1).find(Line(kReports)), std::string::npos);
}

}  // namespace
}  // namespace cfsnav::learner
