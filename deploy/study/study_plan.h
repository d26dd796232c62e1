// A study's runs, planned: one per (method, seed), each with its run directory and its resolved
// config, and the out_dir claimed for the study (cfsnav-study's step 1; study_command.h).
// Pure functions but ClaimOutDir (which writes <out_dir>/study.pbtxt); thread-compatible.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "actor/eval/study.h"
#include "common/util/status.h"
#include "config.pb.h"
#include "eval_suite.pb.h"
#include "study.pb.h"

namespace cfsnav::deploy {

struct StudyRun {
  const actor::eval::StudyMethod* method;
  uint64_t seed;
  std::string dir;
  config::Config config;  // the method's, with the study's, its own and the seed's overrides
  std::string name() const { return method->label() + "/seed" + std::to_string(seed); }
};

// The --set overrides a run trains with: the study's, the method's, then seed=S.
std::vector<std::string> RunOverrides(const actor::eval::Study& study, const actor::eval::StudyMethod& method,
                                      uint64_t seed);
// Every run's config resolved and checked; InvalidArgument naming the method and the field
// (validation episodes that are the suite's are refused).
Expected<std::vector<StudyRun>> PlanRuns(const actor::eval::Study& study, const actor::eval::StudyLayout& layout,
                                         const actor::eval::EvalSuite& suite);
// The study that owns out_dir: this one, or a refusal naming the other; `claim`: written there.
Status ClaimOutDir(const actor::eval::Study& study, const actor::eval::StudyLayout& layout, bool claim);
// A run's newest checkpoint's updates, and its metrics log's last update (0 without them).
int64_t NewestUpdates(const std::string& run_dir);
int64_t LoggedUpdates(const std::string& run_dir);

}  // namespace cfsnav::deploy
