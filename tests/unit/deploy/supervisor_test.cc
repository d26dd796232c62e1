#include "deploy/supervisor.h"

#include <signal.h>

#include <gtest/gtest.h>

namespace cfsnav::deploy {
namespace {

using namespace std::chrono_literals;
using Kind = SupervisorAction::Kind;
using Actions = std::vector<SupervisorAction>;

// A learner (0) and two actors (1, 2), on a clock of the test's own.
class SupervisorTest : public ::testing::Test {
 protected:
  SupervisorTest() : supervisor_({"learner", "actor-0", "actor-1"}, Options()) {}
  static SupervisorOptions Options() {
    SupervisorOptions o;
    o.max_restarts = 2;
    o.restart_backoff = 500ms;
    o.stop_timeout = 10s;
    return o;
  }
  Actions At(std::chrono::milliseconds t) { return supervisor_.Step(start_ + t); }
  void Exit(int process, ExitStatus exit, std::chrono::milliseconds t) {
    supervisor_.OnExit(process, exit, start_ + t);
  }

  Supervisor supervisor_;
  const Supervisor::Clock::time_point start_{};
};

TEST_F(SupervisorTest, EveryProcessStartsAtTheFirstStepAndOnlyThen) {
  EXPECT_EQ(At(0ms), (Actions{{Kind::kStart, 0}, {Kind::kStart, 1}, {Kind::kStart, 2}}));
  EXPECT_EQ(supervisor_.running(), 3);
  EXPECT_TRUE(At(100ms).empty());
  EXPECT_FALSE(supervisor_.over());
}

TEST_F(SupervisorTest, ACrashIsRestartedAfterABackoffThatDoubles) {
  At(0ms);
  Exit(1, {.code = 1, .signal = 0}, 1000ms);
  EXPECT_EQ(supervisor_.TakeLog(), (std::vector<std::string>{"actor-0 ended (exit 1); restarting in 500 ms"}));
  EXPECT_TRUE(At(1499ms).empty());
  EXPECT_EQ(At(1500ms), (Actions{{Kind::kStart, 1}}));
  Exit(1, {.code = 0, .signal = SIGSEGV}, 2000ms);
  EXPECT_EQ(supervisor_.TakeLog(), (std::vector<std::string>{"actor-0 ended (signal 11); restarting in 1000 ms"}));
  EXPECT_TRUE(At(2999ms).empty());
  EXPECT_EQ(At(3000ms), (Actions{{Kind::kStart, 1}}));
  EXPECT_FALSE(supervisor_.failed());
}

TEST_F(SupervisorTest, MoreCrashesThanAllowedGiveTheProcessUp) {
  At(0ms);
  for (int crash = 1; crash <= 2; ++crash) {
    Exit(2, {.code = 1, .signal = 0}, std::chrono::milliseconds(10000 * crash));
    EXPECT_EQ(At(std::chrono::milliseconds(10000 * crash + 5000)), (Actions{{Kind::kStart, 2}}));
  }
  supervisor_.TakeLog();
  Exit(2, {.code = 1, .signal = 0}, 40000ms);
  EXPECT_EQ(supervisor_.TakeLog(), (std::vector<std::string>{"actor-1 crashed 3 times: giving up"}));
  EXPECT_TRUE(At(100000ms).empty());
  EXPECT_TRUE(supervisor_.failed());
  EXPECT_FALSE(supervisor_.stopping());  // the learner and the other actor go on
  EXPECT_EQ(supervisor_.running(), 2);
}

TEST_F(SupervisorTest, BadInputIsNotRestarted) {
  At(0ms);
  Exit(1, {.code = 2, .signal = 0}, 100ms);
  EXPECT_EQ(supervisor_.TakeLog(), (std::vector<std::string>{"actor-0 refused its input (exit 2): not restarting"}));
  EXPECT_TRUE(At(10000ms).empty());
  EXPECT_TRUE(supervisor_.failed());
}

TEST_F(SupervisorTest, AStopTerminatesTheActorsThenTheLearnerAndKillsWhatOutlivesTheTimeout) {
  At(0ms);
  Exit(2, {.code = 1, .signal = 0}, 500ms);  // waiting for its restart when the stop comes
  supervisor_.RequestStop("signal", start_ + 1000ms);
  EXPECT_TRUE(supervisor_.stopping());
  EXPECT_EQ(At(1000ms), (Actions{{Kind::kTerminate, 1}}));  // actor-1 is not restarted
  EXPECT_TRUE(At(1200ms).empty());                          // the learner waits for the actors
  Exit(1, {.code = 0, .signal = SIGTERM}, 1500ms);
  EXPECT_EQ(At(1500ms), (Actions{{Kind::kTerminate, 0}}));
  EXPECT_TRUE(At(5000ms).empty());
  EXPECT_EQ(At(11000ms), (Actions{{Kind::kKill, 0}}));
  Exit(0, {.code = 0, .signal = SIGKILL}, 11100ms);
  EXPECT_TRUE(supervisor_.over());
  EXPECT_TRUE(supervisor_.failed());  // killed: it did not stop by itself
  const std::vector<std::string> log = supervisor_.TakeLog();
  EXPECT_EQ(log.front(), "actor-1 ended (exit 1); restarting in 500 ms");
  EXPECT_EQ(log[1], "stopping (signal)");
  EXPECT_EQ(log.back(), "learner did not stop in time: SIGKILL");
}

TEST_F(SupervisorTest, ACleanStopIsNoFailure) {
  At(0ms);
  supervisor_.RequestStop("duration", start_ + 100ms);
  EXPECT_EQ(At(100ms), (Actions{{Kind::kTerminate, 1}, {Kind::kTerminate, 2}}));
  Exit(1, {.code = 0, .signal = 0}, 200ms);
  Exit(2, {.code = 0, .signal = SIGTERM}, 300ms);
  EXPECT_EQ(At(300ms), (Actions{{Kind::kTerminate, 0}}));
  Exit(0, {.code = 0, .signal = 0}, 400ms);
  EXPECT_TRUE(supervisor_.over());
  EXPECT_FALSE(supervisor_.failed());
}

TEST_F(SupervisorTest, TheLearnerFinishingEndsTheRun) {
  At(0ms);
  Exit(0, {.code = 0, .signal = 0}, 5000ms);
  EXPECT_EQ(supervisor_.TakeLog(), (std::vector<std::string>{"stopping (learner finished)"}));
  EXPECT_EQ(At(5000ms), (Actions{{Kind::kTerminate, 1}, {Kind::kTerminate, 2}}));
  Exit(1, {.code = 0, .signal = 0}, 5100ms);
  Exit(2, {.code = 0, .signal = 0}, 5200ms);
  EXPECT_TRUE(At(5200ms).empty());  // the learner has already ended
  EXPECT_TRUE(supervisor_.over());
  EXPECT_FALSE(supervisor_.failed());
}

TEST_F(SupervisorTest, AProcessThatCannotStartCountsAsACrash) {
  At(0ms);
  supervisor_.OnStartFailed(1, start_ + 10ms);
  EXPECT_EQ(supervisor_.TakeLog(), (std::vector<std::string>{"actor-0 ended (could not start); restarting in 500 ms"}));
  EXPECT_EQ(At(510ms), (Actions{{Kind::kStart, 1}}));
}

}  // namespace
}  // namespace cfsnav::deploy
