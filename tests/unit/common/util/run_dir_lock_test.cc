#include "common/util/run_dir_lock.h"

#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "common/util/memory.h"

namespace cfsnav {
namespace {

namespace fs = std::filesystem;

TEST(RunDirLockTest, OneHolderAtATimeAndTheSecondIsToldWho) {
  const fs::path dir = fs::temp_directory_path() / ("cfsnav_lock_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    auto first = RunDirLock::Acquire(dir.string(), "learner");
    ASSERT_TRUE(first.ok()) << first.status().message();
    auto second = RunDirLock::Acquire(dir.string(), "learner");
    ASSERT_FALSE(second.ok());
    EXPECT_EQ(second.status().code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(second.status().message().find("pid " + std::to_string(::getpid())), std::string::npos)
        << second.status().message();
  }
  EXPECT_TRUE(RunDirLock::Acquire(dir.string(), "learner").ok());  // released with its holder
  EXPECT_EQ(RunDirLock::Acquire((dir / "missing").string(), "learner").status().code(), StatusCode::kInvalidArgument);
  fs::remove_all(dir);
}

TEST(MemoryTest, AvailableMemoryIsReported) {
  const int64_t available = AvailableMemoryBytes();
  EXPECT_GT(available, int64_t{1} << 20);
}

}  // namespace
}  // namespace cfsnav
