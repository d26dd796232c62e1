#include "deploy/study/study_evaluation.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <span>

#include <google/protobuf/text_format.h>

#include "actor/eval/suite_evaluation.h"
#include "common/checkpoint/checkpoint_policy.h"
#include "common/checkpoint/checkpoint_store.h"
#include "common/util/atomic_file.h"
#include "common/util/crc32.h"
#include "common/util/subprocess.h"

namespace cfsnav::deploy {
namespace {

namespace fs = std::filesystem;
using actor::eval::EvalSuite;
using actor::eval::EvaluateOnSuite;
using actor::eval::LoadRunResult;
using actor::eval::PolicyResults;
using actor::eval::StudyLayout;
using actor::eval::StudyResultOf;
using actor::eval::StudyRunResult;

std::string SuiteFingerprint(const EvalSuite& suite) {
  const std::string bytes = suite.SerializeAsString();
  char hex[16];
  std::snprintf(hex, sizeof(hex), "%08x", Crc32(std::as_bytes(std::span(bytes.data(), bytes.size()))));
  return hex;
}

}  // namespace

Expected<StudyRunResult> EvaluateRun(const StudyRun& run, const StudyLayout& layout, const EvalSuite& suite, int jobs,
                                     const std::string& bin_dir) {
  if (run.config.eval().every_updates() > 0) {
    // The launcher validates the final checkpoint before it ends; one stopped before that left
    // it to here (a validated checkpoint is not evaluated again).
    auto validate = Subprocess::Exec({bin_dir + "/cfsnav-eval", "--validate", run.dir},
                                     {.output_file = run.dir + "/validate.log", .environment = {}});
    if (validate.ok()) (void)validate->Wait(std::chrono::hours(24));
  }
  const checkpoint::CheckpointStore store(run.dir, 1);
  const std::string chosen = fs::exists(store.BestPath()) ? store.BestPath() : run.dir;
  CFSNAV_ASSIGN_OR_RETURN(const checkpoint::CheckpointPolicy p, checkpoint::LoadCheckpointPolicy(chosen));
  const std::string fingerprint = SuiteFingerprint(suite);
  const std::string file = layout.ResultFile(run.method->label(), run.seed);
  if (const auto kept = fs::exists(file) ? LoadRunResult(file, run.method->label(), run.seed)
                                         : Expected<StudyRunResult>(NotFound(file));
      kept.ok() && kept->checkpoint() == p.source && kept->updates() == p.updates &&
      kept->suite_fingerprint() == fingerprint) {
    std::printf("cfsnav-study: %s: evaluated before (%s, %lld updates)\n", run.name().c_str(), p.source.c_str(),
                static_cast<long long>(p.updates));
    return *kept;
  }
  std::printf("cfsnav-study: evaluating %s: %s (%lld updates)\n", run.name().c_str(), p.source.c_str(),
              static_cast<long long>(p.updates));
  std::fflush(stdout);
  CFSNAV_ASSIGN_OR_RETURN(const PolicyResults r, EvaluateOnSuite(suite, p, p.config, run.name(), jobs));
  StudyRunResult out = StudyResultOf(r);
  out.set_method(run.method->label());
  out.set_seed(run.seed);
  out.set_suite_fingerprint(fingerprint);
  std::error_code ec;
  fs::create_directories(fs::path(file).parent_path(), ec);
  std::string text;
  google::protobuf::TextFormat::PrintToString(out, &text);
  CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(file, text));
  return out;
}

}  // namespace cfsnav::deploy
