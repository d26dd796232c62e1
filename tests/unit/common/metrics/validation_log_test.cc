#include "common/metrics/validation_log.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace cfsnav::metrics {
namespace {

namespace fs = std::filesystem;

fs::path TempLog(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / (name + std::to_string(::getpid()) + ".jsonl");
  fs::remove(p);
  return p;
}

ValidationResult Result(int64_t update, double success, double spl) {
  ValidationResult v;
  v.update = update;
  v.success_rate = success;
  v.spl = spl;
  v.extra_distance = 0.25;
  v.speed = 1.125;
  v.uav_episodes = 40;
  v.seconds = 12.5;
  v.best_update = update;
  v.best_success_rate = success;
  return v;
}

TEST(ValidationLogTest, LinesReadBackAsWrittenAndATornTailIsPassedOver) {
  const fs::path path = TempLog("validation_log");
  ASSERT_TRUE(AppendValidation(path.string(), Result(500, 0.75, 0.5)).ok());
  ASSERT_TRUE(AppendValidation(path.string(), Result(1000, 0.875, 0.625)).ok());
  std::ofstream(path, std::ios::app) << "{\"update\":1500,\"succ";
  const std::vector<ValidationResult> read = ReadValidationLog(path.string());
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[1].update, 1000);
  EXPECT_EQ(read[1].success_rate, 0.875);
  EXPECT_EQ(read[1].spl, 0.625);
  EXPECT_EQ(read[1].extra_distance, 0.25);
  EXPECT_EQ(read[1].speed, 1.125);
  EXPECT_EQ(read[1].uav_episodes, 40);
  EXPECT_EQ(read[1].seconds, 12.5);
  EXPECT_EQ(read[1].best_update, 1000);
  fs::remove(path);
}

TEST(ValidationLogTest, AMissingFileIsAnEmptyLogAndALineWithoutAFieldIsRefusedNamingIt) {
  EXPECT_TRUE(ReadValidationLog("/nonexistent/eval.jsonl").empty());
  MetricsRecord r = Result(500, 0.5, 0.5).ToRecord();
  MetricsRecord without;
  for (const auto& [name, value] : r.values()) {
    if (name != "spl") without.Set(name, value);
  }
  const auto refused = ValidationResult::FromRecord(without);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("\"spl\""), std::string::npos);
}

// Found by study_fuzz: an update of inf reached the cast to int64 (undefined behaviour).
TEST(ValidationLogTest, ACountThatIsNotOneIsRefusedNamingIt) {
  const std::string line = Result(500, 0.5, 0.5).ToRecord().ToJson();
  for (const char* bad : {"inf", "1e300", "-1", "2.5"}) {
    std::string text = line;
    text.replace(text.find("500"), 3, bad);
    const auto v = ParseValidationLine(text);
    ASSERT_FALSE(v.ok()) << text;
    EXPECT_NE(v.status().message().find("\"update\""), std::string::npos) << v.status().message();
  }
  EXPECT_TRUE(ParseValidationLine(line).ok());
}

TEST(ValidationLogTest, TheBestIsTheHighestSuccessThenTheHigherSplAndTiesKeepTheEarlier) {
  EXPECT_TRUE(BetterValidation(Result(2, 0.9, 0.1), Result(1, 0.8, 0.9)));
  EXPECT_TRUE(BetterValidation(Result(2, 0.9, 0.8), Result(1, 0.9, 0.7)));
  EXPECT_FALSE(BetterValidation(Result(2, 0.9, 0.7), Result(1, 0.9, 0.7)));
  EXPECT_FALSE(BetterValidation(Result(2, 0.8, 0.9), Result(1, 0.9, 0.1)));
}

TEST(ValidationLogTest, TheWatchSeesANewLineWhenTheFileGrows) {
  const fs::path path = TempLog("validation_watch");
  ValidationLogWatch watch(path.string());
  EXPECT_FALSE(watch.Latest().has_value());
  ASSERT_TRUE(AppendValidation(path.string(), Result(500, 0.75, 0.5)).ok());
  ASSERT_EQ(watch.Latest()->update, 500);
  ASSERT_TRUE(AppendValidation(path.string(), Result(1000, 0.5, 0.5)).ok());
  EXPECT_EQ(watch.Latest()->update, 1000);
  EXPECT_EQ(watch.Latest()->update, 1000);
  fs::remove(path);
}

}  // namespace
}  // namespace cfsnav::metrics
