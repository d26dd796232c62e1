// cfsnav-launch: the local cluster (deploy/local_cluster.h). Starts the learner and N actors as
// separate processes, prefixes their output lines with the process name, restarts a crashed
// actor or learner (which resumes from its checkpoint) with exponential backoff, prints a
// progress line every 5 s from the learner's metrics log, and on SIGINT/SIGTERM stops
// everything cleanly (SIGTERM to the actors, then to the learner, SIGKILL after --stop-timeout;
// deploy/supervisor.h). --duration and --max-updates end the run by themselves. With
// eval.every_updates it validates every checkpoint on that grid, in order, and the final one
// (deploy/validation_runner.h: eval.jsonl, best.pb). --validate-only runs that validation alone
// on a run directory a learner elsewhere writes (docker-compose's validator service). Exit code: 0
// when every process ended well, 1 when one failed for good (more than --max-restarts
// crashes), 2 for bad input.
//   build/bin/cfsnav-launch --config configs/quickstart.pbtxt [--actors N] [--run-dir DIR]
#include <filesystem>
#include <optional>
#include <string>

#include "common/config/config_cli.h"
#include "common/util/stop_signal.h"
#include "deploy/local_cluster.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  FlagParser flags("cfsnav-launch", "Run the learner and N actors on this machine (the local cluster).");
  CommonFlags common;
  AddCommonFlags(&flags, &common);
  std::optional<int64_t> actors, max_updates;
  std::optional<double> duration;
  int64_t max_restarts = 5;
  double stop_timeout = 20;
  std::string run_dir;
  bool validate_only = false, fresh = false;
  flags.AddInt("actors", &actors, {1, 256}, "actor processes (default: actor.num_actors)");
  flags.AddString("run-dir", &run_dir, "run directory (default: learner.run_dir)");
  flags.AddDouble("duration", &duration, {0.001, 1e9}, "stop after this many seconds (default: when the learner ends)");
  flags.AddInt("max-updates", &max_updates, {1, int64_t{1} << 40}, "stop when the learner reaches this many updates");
  flags.AddInt("max-restarts", &max_restarts, {0, 1000}, "crashes after which a process is given up (default 5)");
  flags.AddDouble("stop-timeout", &stop_timeout, {0.1, 3600}, "seconds from SIGTERM to SIGKILL (default 20)");
  flags.AddBool("fresh", &fresh,
                "the learner's --fresh: when every checkpoint is corrupt, set them aside and start from update 0");
  flags.AddBool("validate-only", &validate_only,
                "no learner or actors: validate the run directory's checkpoints as a learner elsewhere writes "
                "them (eval section), until stopped");
  MainSpec spec{"launch", &flags, &common, nullptr, [&](const config::Config& cfg) -> Status {
                  deploy::ClusterOptions o;
                  o.bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path().string();
                  o.shared_args = {"--config", common.config_path};
                  for (const auto& s : common.overrides) o.shared_args.insert(o.shared_args.end(), {"--set", s});
                  if (!common.log_level.empty())
                    o.shared_args.insert(o.shared_args.end(), {"--log-level", common.log_level});
                  o.run_dir = run_dir.empty() ? cfg.learner().run_dir() : run_dir;
                  o.actors = static_cast<int>(actors.value_or(cfg.actor().num_actors()));
                  o.max_updates = max_updates;
                  o.fresh_over_corrupt = fresh;
                  o.duration_s = duration;
                  o.supervisor.max_restarts = static_cast<int>(max_restarts);
                  o.validation.every_updates = cfg.eval().every_updates();
                  o.validation.niceness = cfg.eval().niceness();
                  o.supervisor.stop_timeout = std::chrono::milliseconds(static_cast<int64_t>(stop_timeout * 1000));
                  if (validate_only) {
                    if (actors || max_updates || duration || fresh) {
                      return InvalidArgument(
                          "--validate-only runs no learner or actors: --actors, --max-updates, --duration and "
                          "--fresh do not apply");
                    }
                    return deploy::RunValidationOnly(o, InstallStopSignal());
                  }
                  return deploy::RunLocalCluster(o, InstallStopSignal());
                }};
  return RunMain(spec, argc, argv);
}
