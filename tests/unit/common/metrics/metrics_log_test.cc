#include "common/metrics/metrics_log.h"

#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace cfsnav::metrics {
namespace {

namespace fs = std::filesystem;

std::string Contents(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

MetricsRecord Record(double update) {
  MetricsRecord r;
  r.Set("update", update);
  return r;
}

fs::path TempLog(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / (name + std::to_string(::getpid()) + ".jsonl");
  fs::remove(p);
  return p;
}

TEST(MetricsLogTest, OpeningCutsATornLastLineAndAppendsWholeLines) {
  const fs::path path = TempLog("metrics_log_torn");
  std::ofstream(path) << "{\"update\":1}\n{\"update\":2}\n{\"upd";  // kill -9 mid-line
  {
    auto log = MetricsLog::Open(path.string());
    ASSERT_TRUE(log.ok()) << log.status().message();
    ASSERT_TRUE(log->Append(Record(3)).ok());
  }
  EXPECT_EQ(Contents(path), "{\"update\":1}\n{\"update\":2}\n{\"update\":3}\n");
  fs::remove(path);
}

// The disk refuses the line part-way (RLIMIT_FSIZE: EFBIG, as ENOSPC): nothing of it stays.
TEST(MetricsLogTest, ALineTheDiskRefusesLeavesNoFragment) {
  const fs::path path = TempLog("metrics_log_full");
  auto log = MetricsLog::Open(path.string());
  ASSERT_TRUE(log.ok());
  ASSERT_TRUE(log->Append(Record(1)).ok());
  const auto size = fs::file_size(path);
  MetricsRecord big;
  for (int i = 0; i < 200; ++i) big.Set("value_" + std::to_string(i), i);
  struct rlimit before {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto previous_handler = ::signal(SIGXFSZ, SIG_IGN);
  struct rlimit limited = before;
  limited.rlim_cur = size + 100;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  const Status refused = log->Append(big);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &before), 0);
  ::signal(SIGXFSZ, previous_handler);
  EXPECT_EQ(refused.code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(fs::file_size(path), size);
  ASSERT_TRUE(log->Append(Record(2)).ok());
  EXPECT_EQ(Contents(path), "{\"update\":1}\n{\"update\":2}\n");
  fs::remove(path);
}

TEST(MetricsLogTest, ReadsEveryLineWithAnUpdateAndSkipsBrokenOnes) {
  const fs::path log = TempLog("metrics_log_read_back");
  std::ofstream(log) << "{\"update\":10,\"critic_loss\":1.5,\"per_actor\":{\"0\":{\"env_steps\":7}}}\n"
                     << "{\"update\":20,\"critic_loss\":null}\n"
                     << "{\"update\":30,\"critic_lo\n";  // cut by a crash
  int skipped = 0;
  const auto records = ReadMetricsLog(log.string(), &skipped);
  ASSERT_TRUE(records.ok()) << records.status().message();
  EXPECT_EQ(skipped, 1);
  ASSERT_EQ(records->size(), 2u);
  EXPECT_TRUE(std::isnan(*(*records)[1].Get("critic_loss")));
  EXPECT_EQ(ReadMetricsLog("/nonexistent/metrics.jsonl").status().code(), StatusCode::kNotFound);
  std::ofstream(log) << "not json\n";
  EXPECT_EQ(ReadMetricsLog(log.string()).status().code(), StatusCode::kInvalidArgument);
  fs::remove(log);
}

}  // namespace
}  // namespace cfsnav::metrics
