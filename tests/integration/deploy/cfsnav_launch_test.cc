// The local cluster as a user runs it: cfsnav-launch with a learner and two actors, real
// processes and real DDS on loopback (a domain of the test's own). kill -9 an actor: the
// launcher restarts it and training continues; kill -9 the learner: it comes back and resumes
// from its checkpoint (updates continue, not from zero); the run ends by itself at
// --max-updates with exit code 0, and the update-to-data ratio held.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double LastField(const fs::path& metrics, const std::string& key) {
  std::ifstream in(metrics);
  std::string line, last;
  while (std::getline(in, line)) last = line;
  std::smatch m;
  return std::regex_search(last, m, std::regex("\"" + key + "\":([-0-9.eE+]+)")) ? std::stod(m[1]) : -1;
}

bool WaitFor(const std::function<bool()>& ok, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

void Kill9(const std::string& pattern) { std::system(("pkill -9 -f -- '" + pattern + "'").c_str()); }

TEST(CfsnavLaunchTest, SurvivesKilledActorAndLearnerAndStopsAtMaxUpdates) {
  const fs::path dir = fs::temp_directory_path() / ("cfsnav_launch_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path config = dir / "cluster.pbtxt", run = dir / "run", out = dir / "launch.log";
  std::ofstream(config) << "env { num_uavs: 4 max_episode_steps: 60 }\n"
                           "camera { width: 32 height: 32 frame_stack: 2 }\n"
                           "network { hidden_dim: 64 num_filters: 8 cfs { mlp_hidden: 16 } }\n"
                           "sac { batch_size: 32 }\n"
                           "replay { capacity: 20000 min_size_to_sample: 200 samples_per_insert: 8 error_buffer: 1024 }\n"
                           "actor { steps_per_batch: 5 random_steps: 50 status_period_s: 0.5 }\n"
                           "learner { broadcast_every_updates: 10 metrics_every_updates: 10 }\n"
                           "checkpoint { every_updates: 100 }\n"
                           "transport { domain_id: " << 1 + (::getpid() * 29) % 200 << " }\n";
  const pid_t launcher = ::fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    const std::string bin = std::string(CFSNAV_BIN_DIR) + "/cfsnav-launch";
    ::execl(bin.c_str(), bin.c_str(), "--config", config.c_str(), "--run-dir", run.c_str(), "--actors", "2",
            "--max-updates", "1200", "--log-level", "info", nullptr);
    ::_exit(127);
  }
  const fs::path metrics = run / "metrics.jsonl";
  const auto updates = [&] { return LastField(metrics, "update"); };
  ASSERT_TRUE(WaitFor([&] { return updates() >= 200; }, 90s)) << Read(out);
  Kill9("cfsnav-actor --actor-id 1 --config " + config.string());
  ASSERT_TRUE(WaitFor([&] { return updates() >= 450; }, 90s)) << Read(out);
  const double before_kill = updates();
  Kill9("cfsnav-learner --run-dir " + run.string());
  int status = 0;
  bool exited = false;
  ASSERT_TRUE(WaitFor([&] { return (exited = ::waitpid(launcher, &status, WNOHANG) == launcher); }, 180s)) << Read(out);
  const std::string log = Read(out);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log;
  EXPECT_NE(log.find("actor-1 ended (signal 9); restarting"), std::string::npos) << log;
  EXPECT_NE(log.find("learner ended (signal 9); restarting"), std::string::npos) << log;
  // It resumed from a checkpoint at least 100 updates in, at most what it had reached.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("resumed from checkpoint at update (\\d+)"))) << log;
  const double resumed = std::stod(m[1]);
  EXPECT_GE(resumed, 100);
  EXPECT_LE(resumed, before_kill);
  EXPECT_EQ(updates(), 1200);
  EXPECT_NE(log.find("stopping (learner finished)"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "ckpt-000000001200.pb"));
  // The update-to-data ratio held since the resume: with 8 samples per inserted step, minimum
  // size 200 and error buffer 1024, the rate limiter keeps 8 x inserted - sampled within
  // 1600 +- 1024 (inserted: accepted steps plus those of episodes begun before the restart).
  const double inserted = LastField(metrics, "env_steps") + LastField(metrics, "orphan_steps");
  const double since = 1200 - resumed;
  EXPECT_NEAR(8 * inserted - 32 * since, 1600, 1024) << "updates since resume " << since << ", inserted " << inserted;
  fs::remove_all(dir);
}

}  // namespace
