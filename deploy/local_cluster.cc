#include "deploy/local_cluster.h"

#include <signal.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "common/metrics/metrics_record.h"
#include "common/metrics/run_layout.h"
#include "common/metrics/training_keys.h"
#include "common/util/subprocess.h"

namespace cfsnav::deploy {
namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  std::string name;
  std::vector<std::string> argv;
  std::optional<Subprocess> process;
};

// The validation's options: the config's, with the cluster's eval binary, args and run directory.
ValidationOptions ValidationOf(const ClusterOptions& o) {
  ValidationOptions v = o.validation;
  v.eval_binary = o.bin_dir + "/cfsnav-eval";
  v.shared_args = o.shared_args;
  v.run_dir = o.run_dir;
  return v;
}

std::vector<Child> ClusterChildren(const ClusterOptions& o) {
  std::vector<Child> children;
  Child learner{"learner", {o.bin_dir + "/cfsnav-learner", "--run-dir", o.run_dir}, std::nullopt};
  learner.argv.insert(learner.argv.end(), o.shared_args.begin(), o.shared_args.end());
  if (o.max_updates)
    learner.argv.insert(learner.argv.end(), {"--set", "learner.max_updates=" + std::to_string(*o.max_updates)});
  if (o.fresh_over_corrupt) learner.argv.push_back("--fresh");
  children.push_back(std::move(learner));
  for (int k = 0; k < o.actors; ++k) {
    Child actor{
        "actor-" + std::to_string(k), {o.bin_dir + "/cfsnav-actor", "--actor-id", std::to_string(k)}, std::nullopt};
    actor.argv.insert(actor.argv.end(), o.shared_args.begin(), o.shared_args.end());
    children.push_back(std::move(actor));
  }
  return children;
}

// Prints what a child wrote, prefixed with its name; at its end, reaps it.
void Drain(Child* c, int index, Supervisor* supervisor, Clock::time_point now) {
  if (!c->process) return;
  const auto print = [c] {
    std::vector<std::string> lines;
    c->process->ReadLines(&lines);
    for (const std::string& line : lines) std::cout << "[" << c->name << "] " << line << "\n";
  };
  print();
  if (const auto exit = c->process->TryWait()) {
    print();  // what it wrote last (all of it is in the pipe by now)
    c->process.reset();
    supervisor->OnExit(index, *exit, now);
  }
}

void Perform(const SupervisorAction& a, std::vector<Child>* children, Supervisor* supervisor, Clock::time_point now) {
  Child& c = (*children)[static_cast<std::size_t>(a.process)];
  switch (a.kind) {
    case SupervisorAction::kStart: {
      auto started = Subprocess::Exec(c.argv, {.output_file = "", .environment = {}, .stop_with_parent = true});
      if (started.ok()) {
        c.process = std::move(*started);
      } else {
        std::cout << "cfsnav-launch: cannot start " << c.name << ": " << started.status().message() << "\n";
        supervisor->OnStartFailed(a.process, now);
      }
      break;
    }
    case SupervisorAction::kTerminate:
      if (c.process) c.process->Signal(SIGTERM);
      break;
    case SupervisorAction::kKill:
      if (c.process) c.process->Signal(SIGKILL);
      break;
  }
}

void PrintProgress(const ClusterOptions& o, double seconds, const Supervisor& supervisor, int processes) {
  const auto m = metrics::ReadLastMetricsRecord(metrics::MetricsLogPath(o.run_dir));
  if (!m.ok()) return;
  const auto field = [&m](std::string_view name) { return m->Get(name).value_or(0.0); };
  namespace key = metrics::training;
  std::printf(
      "cfsnav-launch: %.0fs | updates %.0f | env steps %.0f | replay %.0f | policy v%.0f | episodes %.0f | "
      "success %.2f | alive %d/%d\n",
      seconds, field(key::kUpdate), field(key::kEnvSteps), field(key::kReplaySize), field(key::kPolicyVersion),
      field(key::kEpisodes), field(key::kSuccessRate), supervisor.running(), processes);
  std::fflush(stdout);
}

}  // namespace

Status RunLocalCluster(const ClusterOptions& o, const std::atomic<bool>& stop) {
  std::signal(SIGPIPE, SIG_IGN);  // a child's closed pipe is an exit to reap, not a reason to die
  std::vector<Child> children = ClusterChildren(o);
  std::vector<std::string> names;
  for (const Child& c : children) names.push_back(c.name);
  Supervisor supervisor(names, o.supervisor);
  ValidationRunner validation(ValidationOf(o));
  CFSNAV_RETURN_IF_ERROR(validation.Check());
  const auto started = Clock::now();
  auto last_progress = started;
  bool announced = false;
  while (!supervisor.over()) {
    std::vector<Subprocess*> reading;
    for (Child& c : children) {
      if (c.process) reading.push_back(&*c.process);
    }
    if (Subprocess* eval = validation.running()) reading.push_back(eval);
    WaitForOutput(reading, std::chrono::milliseconds(200));
    const auto now = Clock::now();
    for (std::size_t i = 0; i < children.size(); ++i) Drain(&children[i], static_cast<int>(i), &supervisor, now);
    const double seconds = std::chrono::duration<double>(now - started).count();
    if (stop) supervisor.RequestStop("signal", now);
    if (o.duration_s && seconds >= *o.duration_s) supervisor.RequestStop("duration", now);
    for (const SupervisorAction& a : supervisor.Step(now)) Perform(a, &children, &supervisor, now);
    for (const std::string& line : supervisor.TakeLog()) std::cout << "cfsnav-launch: " << line << "\n";
    validation.Poll(!supervisor.stopping());
    if (!announced) {
      std::cout << "cfsnav-launch: learner + " << o.actors << " actors, run directory " << o.run_dir << "\n";
      announced = true;
    }
    std::cout.flush();
    if (now - last_progress >= o.progress_period) {
      last_progress = now;
      PrintProgress(o, seconds, supervisor, static_cast<int>(children.size()));
    }
  }
  validation.Finish(!stop);
  std::cout << "cfsnav-launch: done" << (supervisor.failed() ? " (a process failed)" : "") << "\n";
  return supervisor.failed() ? Internal("a process failed for good") : Status::Ok();
}

Status RunValidationOnly(const ClusterOptions& o, const std::atomic<bool>& stop) {
  if (o.validation.every_updates <= 0) {
    // Not an error: a deployment's validator beside a config without validation has nothing
    // to do (docker-compose does not restart it after a clean exit).
    std::cout << "cfsnav-launch: eval.every_updates is 0 in this config: nothing to validate\n";
    return Status::Ok();
  }
  ValidationRunner validation(ValidationOf(o));
  CFSNAV_RETURN_IF_ERROR(validation.Check());
  std::cout << "cfsnav-launch: validating " << o.run_dir << " every " << o.validation.every_updates
            << " updates until stopped\n";
  while (!stop) {
    Subprocess* eval = validation.running();
    if (eval != nullptr) {
      Subprocess* const one[] = {eval};
      WaitForOutput(one, std::chrono::milliseconds(200));
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the launcher's period
    }
    validation.Poll(/*may_start=*/true);
    std::cout.flush();
  }
  validation.Finish(/*validate_last=*/false);
  std::cout << "cfsnav-launch: done\n";
  return Status::Ok();
}

}  // namespace cfsnav::deploy
