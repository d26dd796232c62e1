#include "common/util/logging.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

namespace cfsnav {
namespace {

TEST(LoggingTest, ParsesEveryLevelName) {
  EXPECT_EQ(*ParseLogLevel("debug"), spdlog::level::debug);
  EXPECT_EQ(*ParseLogLevel("off"), spdlog::level::off);
  const auto bad = ParseLogLevel("loud");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(),
            "--log-level = \"loud\": must be one of trace, debug, info, warn, error, critical, off");
}

TEST(LoggingTest, EveryLineCarriesRoleAndActorId) {
  const auto path =
      std::filesystem::temp_directory_path() / ("cfsnav_logging_test_" + std::to_string(::getpid()) + ".log");
  std::filesystem::remove(path);
  ASSERT_TRUE(InitLogging({"actor", 3, "debug", path.string()}).ok());
  spdlog::debug("hello {}", 42);
  spdlog::trace("not shown");
  spdlog::default_logger()->flush();
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("[actor-3] [debug] hello 42"), std::string::npos) << text.str();
  EXPECT_EQ(text.str().find("not shown"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(LoggingTest, AnUnwritableLogFileIsAnError) {
  const Status s = InitLogging({"learner", std::nullopt, "info", "/dev/null/y.log"});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("--log-file"), std::string::npos);
}

TEST(LogLimiterTest, OneLinePerPeriodSayingHowManyWereHeldBack) {
  using namespace std::chrono_literals;
  LogLimiter limiter(10s);
  const auto t0 = std::chrono::steady_clock::time_point{} + 1h;
  int64_t held_back = -1;
  EXPECT_TRUE(limiter.Allow(t0, &held_back));  // the first at once
  EXPECT_EQ(held_back, 0);
  for (int i = 1; i <= 5; ++i) EXPECT_FALSE(limiter.Allow(t0 + i * 1s, &held_back));
  EXPECT_FALSE(limiter.Allow(t0 + 9999ms, &held_back));
  EXPECT_TRUE(limiter.Allow(t0 + 10s, &held_back));
  EXPECT_EQ(held_back, 6);
  EXPECT_TRUE(limiter.Allow(t0 + 30s, &held_back));  // a quiet period: nothing held back
  EXPECT_EQ(held_back, 0);
  EXPECT_EQ(LogLimiter::HeldBackNote(0), "");
  EXPECT_EQ(LogLimiter::HeldBackNote(6), " (6 more refused since the last such line)");
}

}  // namespace
}  // namespace cfsnav
