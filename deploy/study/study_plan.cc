#include "deploy/study/study_plan.h"

#include <filesystem>

#include <google/protobuf/text_format.h>

#include "common/checkpoint/checkpoint_store.h"
#include "common/config/config_cli.h"
#include "common/config/config_loader.h"
#include "common/metrics/metrics_record.h"
#include "common/metrics/run_layout.h"
#include "common/metrics/training_keys.h"
#include "common/util/atomic_file.h"

namespace cfsnav::deploy {

namespace fs = std::filesystem;
using actor::eval::EvalSuite;
using actor::eval::Study;
using actor::eval::StudyLayout;
using actor::eval::StudyMethod;

std::vector<std::string> RunOverrides(const Study& study, const StudyMethod& method, uint64_t seed) {
  std::vector<std::string> sets(study.set().begin(), study.set().end());
  sets.insert(sets.end(), method.set().begin(), method.set().end());
  sets.push_back("seed=" + std::to_string(seed));
  return sets;
}

Expected<std::vector<StudyRun>> PlanRuns(const Study& study, const StudyLayout& layout, const EvalSuite& suite) {
  std::vector<StudyRun> runs;
  for (const StudyMethod& method : study.method()) {
    for (uint64_t seed : study.seeds()) {
      StudyRun run{&method, seed, layout.RunDir(method.label(), seed), {}};
      CommonFlags flags;
      flags.config_path = method.config();
      flags.overrides = RunOverrides(study, method, seed);
      auto resolved = ResolveConfig(flags);
      if (!resolved.ok()) {
        return InvalidArgument("method \"" + method.label() + "\" (" + method.config() +
                               "): " + resolved.status().message());
      }
      run.config = std::move(*resolved);
      if (run.config.eval().every_updates() > 0 && run.config.eval().seed() == suite.seed()) {
        return InvalidArgument("method \"" + method.label() +
                               "\": eval.seed = " + std::to_string(run.config.eval().seed()) +
                               ": the suite's seed; validation episodes must not be the test episodes");
      }
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

Status ClaimOutDir(const Study& study, const StudyLayout& layout, bool claim) {
  if (fs::exists(layout.StudyFile())) {
    Study owner;
    CFSNAV_RETURN_IF_ERROR(LoadTextProtoFile(layout.StudyFile(), "study", &owner));
    if (StudyIdentity(owner) != StudyIdentity(study)) {
      return InvalidArgument(layout.out_dir + ": holds the runs of another study (\"" + owner.name() +
                             "\", other methods or overrides; " + layout.StudyFile() +
                             "): give this study another out_dir");
    }
  }
  if (!claim) return Status::Ok();
  std::error_code ec;
  fs::create_directories(layout.out_dir, ec);
  if (ec) return InvalidArgument("out_dir = " + layout.out_dir + ": " + ec.message());
  std::string text;
  google::protobuf::TextFormat::PrintToString(study, &text);
  return WriteFileAtomically(layout.StudyFile(), text);
}

int64_t NewestUpdates(const std::string& run_dir) {
  const auto files = checkpoint::CheckpointStore(run_dir, 1).List();
  if (files.empty()) return 0;
  return checkpoint::CheckpointStore::UpdatesOfName(files.back()).value_or(0);
}

int64_t LoggedUpdates(const std::string& run_dir) {
  const auto m = metrics::ReadLastMetricsRecord(metrics::MetricsLogPath(run_dir));
  return m.ok() ? static_cast<int64_t>(m->Get(metrics::training::kUpdate).value_or(0)) : 0;
}

}  // namespace cfsnav::deploy
