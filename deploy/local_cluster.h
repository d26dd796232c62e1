// cfsnav-launch's run: the learner and N actors as child processes of this one (Subprocess),
// supervised by a Supervisor (restarts with backoff, staged shutdown, give-up):
//
//   RunLocalCluster --Exec--> cfsnav-learner --config C --run-dir D [--set learner.max_updates=U] [--fresh]
//                   --Exec--> cfsnav-actor --config C --actor-id K   (K = 0..N-1)
//                   <--pipes-- their stdout and stderr, printed line by line as "[name] line"
//   every 200 ms: reap exits, ask for a stop (`stop` set, --duration reached), perform the
//   supervisor's actions, start a validation when a checkpoint is due (deploy/validation_runner.h:
//   cfsnav-eval --validate, niced); every progress_period: one progress line from the learner's
//   metrics log (common/metrics/metrics_record.h)
//   at the end: a run that ended by itself (its updates, --duration) waits for the validation of
//   its last checkpoint; a stop by signal ends the running validation
//
// Call from one thread (the main thread: the children's parent-death signal follows it).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/util/status.h"
#include "deploy/supervisor.h"
#include "deploy/validation_runner.h"

namespace cfsnav::deploy {

struct ClusterOptions {
  std::string bin_dir;                   // where cfsnav-learner and cfsnav-actor are
  std::vector<std::string> shared_args;  // given to every process: --config, --set, --log-level
  std::string run_dir;
  int actors = 1;
  std::optional<int64_t> max_updates;  // the learner's learner.max_updates
  bool fresh_over_corrupt = false;     // the learner's --fresh (learner/learner.h StartOptions)
  std::optional<double> duration_s;    // stop after this long; else when the learner ends or `stop`
  SupervisorOptions supervisor;
  ValidationOptions validation;  // its run_dir, binary and args are filled from the above
  std::chrono::milliseconds progress_period{5000};
};

// Runs until every process has ended after a stop. OK when every one ended well; Internal when
// one failed for good (the launcher's exit 1); InvalidArgument, before anything starts, when the
// validation's scenarios are refused.
Status RunLocalCluster(const ClusterOptions& options, const std::atomic<bool>& stop);

// cfsnav-launch --validate-only: the validation alone, of a run directory that a learner
// elsewhere trains (docker-compose's validator service, on the learner's volume): every
// checkpoint on the eval.every_updates grid as it appears, until `stop`, which leaves the
// queue pinned for the next start. With eval.every_updates 0 it says so and returns OK at once;
// InvalidArgument when the validation's scenarios are refused.
Status RunValidationOnly(const ClusterOptions& options, const std::atomic<bool>& stop);

}  // namespace cfsnav::deploy
