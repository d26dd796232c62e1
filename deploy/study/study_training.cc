#include "deploy/study/study_training.h"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include "common/util/stop_signal.h"
#include "common/util/subprocess.h"

namespace cfsnav::deploy {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using actor::eval::Study;

std::string Duration(double seconds) {
  const int64_t s = static_cast<int64_t>(seconds);
  char text[32];
  std::snprintf(text, sizeof(text), "%lld:%02lld:%02lld", static_cast<long long>(s / 3600),
                static_cast<long long>(s / 60 % 60), static_cast<long long>(s % 60));
  return text;
}

}  // namespace

Status TrainRuns(const Study& study, std::vector<StudyRun>* runs, int parallel, const std::string& bin_dir) {
  const std::atomic<bool>& stop = InstallStopSignal();
  std::vector<StudyRun*> pending;
  int finished = 0;
  for (StudyRun& run : *runs) {
    if (NewestUpdates(run.dir) >= study.max_updates()) {
      ++finished;
    } else {
      pending.push_back(&run);
    }
  }
  const int total = static_cast<int>(runs->size());
  std::printf("cfsnav-study: %d of %d trainings finished, %zu to run, %d at a time\n", finished, total, pending.size(),
              parallel);
  std::fflush(stdout);
  struct Running {
    StudyRun* run;
    int slot;
    Subprocess process;
  };
  std::vector<Running> running;
  std::vector<std::string> failed;
  std::map<StudyRun*, int64_t> at_start;  // updates when this invocation started the run
  const auto began = Clock::now();
  auto last_progress = began;
  std::size_t next = 0;
  // After a stop, only the running trainings are waited for: the pending ones are the rerun's.
  while ((!stop && next < pending.size()) || !running.empty()) {
    while (!stop && next < pending.size() && static_cast<int>(running.size()) < parallel) {
      StudyRun* run = pending[next++];
      std::vector<bool> used(static_cast<std::size_t>(parallel), false);
      for (const Running& r : running) used[static_cast<std::size_t>(r.slot)] = true;
      const int slot = static_cast<int>(std::find(used.begin(), used.end(), false) - used.begin());
      std::error_code ec;
      fs::create_directories(run->dir, ec);
      std::vector<std::string> argv = {
          bin_dir + "/cfsnav-launch",         "--config", run->method->config(), "--run-dir", run->dir, "--max-updates",
          std::to_string(study.max_updates())};
      for (const std::string& set : RunOverrides(study, *run->method, run->seed)) {
        argv.insert(argv.end(), {"--set", set});
      }
      argv.insert(argv.end(), {"--set", "transport.domain_id=" + std::to_string(study.domain_base() + slot), "--set",
                               "dashboard.port=0"});
      auto started = Subprocess::Exec(argv, {.output_file = run->dir + "/launch.log",
                                             .environment = {},
                                             .stop_with_parent = true,
                                             .niceness = 0,
                                             .append_output = true});
      if (!started.ok()) return Internal("cannot start cfsnav-launch: " + started.status().message());
      at_start[run] = LoggedUpdates(run->dir);
      std::printf("cfsnav-study: training %s (from %lld updates, DDS domain %d; log %s/launch.log)\n",
                  run->name().c_str(), static_cast<long long>(NewestUpdates(run->dir)), study.domain_base() + slot,
                  run->dir.c_str());
      std::fflush(stdout);
      running.push_back({run, slot, std::move(*started)});
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    if (stop) {
      for (Running& r : running) r.process.Signal(SIGTERM);
    }
    for (auto it = running.begin(); it != running.end();) {
      const auto exit = it->process.TryWait();
      if (!exit) {
        ++it;
        continue;
      }
      if (exit->clean() && NewestUpdates(it->run->dir) >= study.max_updates()) {
        ++finished;
        std::printf("cfsnav-study: %s finished\n", it->run->name().c_str());
      } else if (!stop) {
        failed.push_back(it->run->name());
        std::printf("cfsnav-study: %s ended with %s before its budget (see %s/launch.log)\n", it->run->name().c_str(),
                    exit->ToString().c_str(), it->run->dir.c_str());
      }
      std::fflush(stdout);
      it = running.erase(it);
    }
    const auto now = Clock::now();
    if (now - last_progress >= std::chrono::seconds(10) && !running.empty()) {
      last_progress = now;
      int64_t gained = 0, remaining = 0;
      std::string states;
      for (StudyRun* run : pending) {
        const int64_t updates = LoggedUpdates(run->dir);
        if (at_start.contains(run)) gained += std::max<int64_t>(0, updates - at_start[run]);
        remaining += std::max<int64_t>(0, study.max_updates() - std::max(updates, NewestUpdates(run->dir)));
      }
      for (const Running& r : running) {
        states += " | " + r.run->name() + " " + std::to_string(LoggedUpdates(r.run->dir)) + "/" +
                  std::to_string(study.max_updates());
      }
      const double seconds = std::chrono::duration<double>(now - began).count();
      const double rate = gained / std::max(seconds, 1e-9);
      std::printf("cfsnav-study: %s | trainings %d/%d done, %zu running%s | %.1f updates/s | ETA %s\n",
                  Duration(seconds).c_str(), finished, total, running.size(), states.c_str(), rate,
                  rate > 0 ? Duration(static_cast<double>(remaining) / rate).c_str() : "-");
      std::fflush(stdout);
    }
  }
  if (stop) return Internal("stopped: rerun the study to continue its trainings");
  if (!failed.empty()) {
    std::string names;
    for (const std::string& n : failed) names += (names.empty() ? "" : ", ") + n;
    return Internal("trainings that did not finish: " + names + " (rerun the study to continue them)");
  }
  return Status::Ok();
}

}  // namespace cfsnav::deploy
