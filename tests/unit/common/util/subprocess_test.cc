#include "common/util/subprocess.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

using namespace std::chrono_literals;

// Every line of a child's output, until it closes it.
std::vector<std::string> AllLines(Subprocess* child) {
  std::vector<std::string> lines;
  const auto end = std::chrono::steady_clock::now() + 30s;
  Subprocess* const children[] = {child};
  while (child->ReadLines(&lines) && std::chrono::steady_clock::now() < end) WaitForOutput(children, 100ms);
  return lines;
}

TEST(SubprocessTest, AProgramsOutputArrivesLineByLineAndItsExitCodeAfter) {
  auto child = Subprocess::Exec({"sh", "-c", "echo one; echo two >&2; printf three; exit 3"},
                                {.output_file = "", .environment = {}, .stop_with_parent = true});
  ASSERT_TRUE(child.ok()) << child.status().message();
  EXPECT_EQ(AllLines(&*child), (std::vector<std::string>{"one", "two", "three"}));
  const auto exit = child->Wait(30s);
  ASSERT_TRUE(exit.ok());
  EXPECT_EQ(exit->code, 3);
  EXPECT_FALSE(exit->clean());
  EXPECT_EQ(exit->ToString(), "exit 3");
  EXPECT_FALSE(child->running());
}

TEST(SubprocessTest, TheEnvironmentIsAddedAndOutputCanGoToAFile) {
  const auto file = std::filesystem::temp_directory_path() / ("cfsnav_subprocess_" + std::to_string(::getpid()));
  auto child = Subprocess::Exec({"sh", "-c", "echo \"$CFSNAV_TEST_VALUE\""},
                                {.output_file = file.string(), .environment = {{"CFSNAV_TEST_VALUE", "42"}}});
  ASSERT_TRUE(child.ok());
  EXPECT_EQ(child->output_fd(), -1);
  ASSERT_TRUE(child->Wait(30s).ok());
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  EXPECT_EQ(text.str(), "42\n");
  std::filesystem::remove(file);
}

TEST(SubprocessTest, AnOutputFileIsAppendedToWhenAsked) {
  const auto file = std::filesystem::temp_directory_path() / ("cfsnav_subprocess_append_" + std::to_string(::getpid()));
  std::ofstream(file) << "before\n";
  auto child = Subprocess::Exec({"sh", "-c", "echo after"}, {.output_file = file.string(),
                                                             .environment = {},
                                                             .stop_with_parent = true,
                                                             .niceness = 0,
                                                             .append_output = true});
  ASSERT_TRUE(child.ok());
  ASSERT_TRUE(child->Wait(30s).ok());
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  EXPECT_EQ(text.str(), "before\nafter\n");
  std::filesystem::remove(file);
}

TEST(SubprocessTest, AChildRunsAtTheNiceValueAsked) {
  auto child =
      Subprocess::Exec({"nice"}, {.output_file = "", .environment = {}, .stop_with_parent = true, .niceness = 7});
  ASSERT_TRUE(child.ok());
  EXPECT_EQ(AllLines(&*child), (std::vector<std::string>{"7"}));
  ASSERT_TRUE(child->Wait(30s).ok());
}

TEST(SubprocessTest, AProgramThatCannotStartExits127SayingWhy) {
  auto child = Subprocess::Exec({"/nonexistent/cfsnav-program"});
  ASSERT_TRUE(child.ok());
  const std::vector<std::string> lines = AllLines(&*child);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("cannot run /nonexistent/cfsnav-program"), std::string::npos) << lines[0];
  EXPECT_EQ(child->Wait(30s)->code, 127);
  EXPECT_EQ(Subprocess::Exec({}).status().code(), StatusCode::kInvalidArgument);
}

TEST(SubprocessTest, AForkedWorkerRunsItsFunctionAndExitsWithItsResult) {
  auto child = Subprocess::Fork([](int pipe_fd) {
    ::dprintf(pipe_fd, "worker %d\n", 7);
    return 5;
  });
  ASSERT_TRUE(child.ok());
  EXPECT_EQ(AllLines(&*child), (std::vector<std::string>{"worker 7"}));
  EXPECT_EQ(child->Wait(30s)->code, 5);
}

TEST(SubprocessTest, ASignalEndsAChildAndWaitSaysWhichAndWhenItRunsOn) {
  auto child = Subprocess::Exec({"sleep", "30"});
  ASSERT_TRUE(child.ok());
  EXPECT_TRUE(child->running());
  EXPECT_FALSE(child->TryWait().has_value());
  EXPECT_EQ(child->Wait(50ms).status().code(), StatusCode::kDeadlineExceeded);
  child->Signal(SIGKILL);
  const auto exit = child->Wait(30s);
  ASSERT_TRUE(exit.ok());
  EXPECT_EQ(exit->signal, SIGKILL);
  EXPECT_EQ(exit->ToString(), "signal 9");
}

TEST(SubprocessTest, AReleasedChildIsReapedByItsPid) {
  auto child = Subprocess::Exec({"sh", "-c", "exit 4"});
  ASSERT_TRUE(child.ok());
  const pid_t pid = child->Release();
  EXPECT_EQ(child->pid(), -1);
  std::optional<ExitStatus> exit;
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (!(exit = TryReap(pid)) && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(exit.has_value());
  EXPECT_EQ(exit->code, 4);
}

// A middle process starts a long-running child and dies: the child gets SIGTERM and ends too.
TEST(SubprocessTest, AChildStopsWithTheProcessThatStartedIt) {
  auto middle = Subprocess::Fork([](int pipe_fd) {
    auto sleeper = Subprocess::Exec({"sleep", "60"});
    if (!sleeper.ok()) return 1;
    ::dprintf(pipe_fd, "%d\n", static_cast<int>(sleeper->Release()));
    return 0;  // exits at once, leaving the sleeper
  });
  ASSERT_TRUE(middle.ok());
  const std::vector<std::string> lines = AllLines(&*middle);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_TRUE(middle->Wait(30s).ok());
  const std::string proc = "/proc/" + lines[0] + "/stat";
  const auto gone = [&] {
    std::ifstream stat(proc);
    std::string pid, name, state;
    return !(stat >> pid >> name >> state) || state == "Z";  // reaped, or a zombie waiting for init
  };
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (!gone() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(gone()) << lines[0] << " still runs";
}

}  // namespace
}  // namespace cfsnav
