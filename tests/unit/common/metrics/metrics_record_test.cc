#include "common/metrics/metrics_record.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

namespace cfsnav::metrics {
namespace {

// Strict JSON (protobuf's parser into google.protobuf.Struct refuses nan, inf and trailing text).
bool IsJson(const std::string& text) {
  google::protobuf::Struct parsed;
  return google::protobuf::util::JsonStringToMessage(text, &parsed).ok();
}

MetricsRecord Sample() {
  MetricsRecord r;
  r.Set("update", 120);
  r.Set("env_steps", 9007199254740000.0);  // beyond 6 digits: written exactly
  r.Set("critic_loss", 0.125);
  r.Set("wall_time", 1234.5678);
  r.SetActor(3, "ingested_steps", 40);
  r.SetActor(0, "policy_latency_ms", 2.5);
  return r;
}

TEST(MetricsRecordTest, ALineReadsBackAsItWasWritten) {
  const MetricsRecord r = Sample();
  const std::string line = r.ToJson();
  EXPECT_TRUE(IsJson(line)) << line;
  EXPECT_EQ(line,
            "{\"update\":120,\"env_steps\":9007199254740000,\"critic_loss\":0.125,\"wall_time\":1234.57,"
            "\"per_actor\":{\"0\":{\"policy_latency_ms\":2.5},\"3\":{\"ingested_steps\":40}}}");
  const auto back = MetricsRecord::Parse(line);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->ToJson(), line);
  EXPECT_EQ(back->Get("env_steps"), 9007199254740000.0);
  EXPECT_EQ(back->GetActor(3, "ingested_steps"), 40);
  EXPECT_EQ(back->GetActor(0, "ingested_steps"), std::nullopt);
  EXPECT_EQ(back->GetActor(7, "ingested_steps"), std::nullopt);
  EXPECT_EQ(back->Get("absent"), std::nullopt);
}

TEST(MetricsRecordTest, NonFiniteValuesAreWrittenAsNullAndReadBackAsNaN) {
  MetricsRecord r;
  r.Set("update", 10);
  r.Set("critic_loss", std::nan(""));
  r.Set("q_mean", std::numeric_limits<double>::infinity());
  r.SetActor(1, "steps_per_second", -std::numeric_limits<double>::infinity());
  const std::string line = r.ToJson();
  EXPECT_EQ(line,
            "{\"update\":10,\"critic_loss\":null,\"q_mean\":null,\"per_actor\":{\"1\":{\"steps_per_second\":null}}}");
  EXPECT_TRUE(IsJson(line)) << line;
  const auto back = MetricsRecord::Parse(line);
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_TRUE(back->Get("critic_loss").has_value());
  EXPECT_TRUE(std::isnan(*back->Get("critic_loss")));
}

TEST(MetricsRecordTest, SettingANameAgainReplacesItInPlace) {
  MetricsRecord r;
  r.Set("a", 1);
  r.Set("b", 2);
  r.Set("a", 3);
  EXPECT_EQ(r.ToJson(), "{\"a\":3,\"b\":2}");
  EXPECT_EQ(MetricsRecord().ToJson(), "{}");
  EXPECT_TRUE(MetricsRecord::Parse("{}").ok());
}

// Logs written before the record existed held bare nan/inf tokens: they still read.
TEST(MetricsRecordTest, OldLinesWithBareNanStillRead) {
  const auto old = MetricsRecord::Parse("{\"update\":5,\"critic_loss\":-nan,\"alpha\":inf}");
  ASSERT_TRUE(old.ok()) << old.status().message();
  EXPECT_TRUE(std::isnan(*old->Get("critic_loss")));
  EXPECT_TRUE(std::isinf(*old->Get("alpha")));
}

TEST(MetricsRecordTest, BrokenLinesAreRefusedNamingTheOffset) {
  for (const char* bad : {"", "not json", "{\"update\":30,\"critic_lo", "{\"update\":1,}", "{\"update\":\"x\"}",
                          "{\"update\":1} trailing", "{\"per_actor\":{\"x\":{}}}", "{\"per_actor\":{\"1\":{\"a\":1}",
                          "{\"a\tb\":1}" /* a raw control character, which JSON has only escaped */}) {
    const auto r = MetricsRecord::Parse(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(r.status().message().find("metrics line, offset "), std::string::npos) << r.status().message();
  }
}

TEST(MetricsRecordTest, TheLastCompleteLineOfALogIsRead) {
  const auto path = std::filesystem::temp_directory_path() / ("cfsnav_metrics_record_" + std::to_string(::getpid()));
  EXPECT_EQ(ReadLastMetricsRecord(path.string()).status().code(), StatusCode::kNotFound);
  std::ofstream(path) << "{\"update\":10}\n{\"update\":20}\n{\"update\":30,\"crit";  // cut by a crash
  const auto last = ReadLastMetricsRecord(path.string());
  ASSERT_TRUE(last.ok()) << last.status().message();
  EXPECT_EQ(last->Get("update"), 20);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cfsnav::metrics
