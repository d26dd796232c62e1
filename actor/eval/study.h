// A study's spec and its arithmetic (idl/study.proto; cfsnav-study runs it: deploy/study/study_command.h).
//   LoadStudy     the file parsed and checked: every error names the field and the value
//   StudyLayout   where its runs and results live under out_dir:
//                   <out_dir>/study.pbtxt                 the study that owns the directory
//                   <out_dir>/runs/<label>/seed<S>/        a training run (cfsnav-launch's run dir)
//                   <out_dir>/eval/<label>/seed<S>.pbtxt   its chosen checkpoint on the suite
//                   <out_dir>/study.{json,csv,md}          the results over seeds (study_report.h)
//                   <out_dir>/answers.md                   their answer table (study_report.h)
//                   <out_dir>/{curves,bars}.png            their charts (common/plot/study_plots.h)
//   Quality       per run, from its validations: when the deterministic validation success
//                 first reached the target (updates, wall time) and the worst validation after
//                 it up to 3x that update count (the stability target)
// (The results over seeds and the comparisons are study_aggregate.h's.)
// Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/util/status.h"
#include "eval_suite.pb.h"
#include "study.pb.h"

namespace cfsnav::actor::eval {

Expected<Study> LoadStudy(const std::string& path);
// The same on a study's text (LoadStudy after reading; the fuzzer's entry): `source` names it.
Expected<Study> ParseStudy(std::string_view text, const std::string& source);

struct StudyLayout {
  std::string out_dir;
  std::string StudyFile() const;
  std::string RunDir(const std::string& label, uint64_t seed) const;
  std::string ResultFile(const std::string& label, uint64_t seed) const;
  std::string JsonReport() const;
  std::string CsvReport() const;
  std::string MarkdownReport() const;
  std::string AnswerReport() const;
  std::string CurvesPlot() const;
  std::string BarsPlot() const;
};
StudyLayout LayoutOf(const Study& study);

// The method the others are compared with: `baseline`, else the last method.
std::string BaselineOf(const Study& study);

// What makes two study files the same study: its name and methods (seeds, budget, suite and
// the rest may change between reruns: runs are added or continued).
std::string StudyIdentity(const Study& study);

// A run's kept result (<out_dir>/eval/<label>/seed<S>.pbtxt) read back and checked: the method
// and seed its path names, every scenario with uav_episodes > 0 and success and SPL in [0, 1].
// Every error names `path`, the field and the value.
Expected<StudyRunResult> LoadRunResult(const std::string& path, const std::string& method, uint64_t seed);
// The same on a result's text (the fuzzer's entry): `source` names it.
Expected<StudyRunResult> ParseRunResult(std::string_view text, const std::string& source, const std::string& method,
                                        uint64_t seed);

// One run's validations against a success target (a fraction, 0.9 for the target).
struct RunQuality {
  bool reached = false;
  int64_t updates = 0;  // of the first validation at or above the target
  double seconds = 0;   // the run's wall time then (NaN when no metrics line says)
  // The lowest validation success after it, up to 3 x `updates`, and the last update that
  // window saw validated (the window is covered when it is >= 3 x `updates`).
  double worst_after = 0;
  int64_t validated_to = 0;
};
// `validations` in update order (eval.jsonl); `wall_time_at(u)`: the run's wall time when it
// reached update u (NaN when unknown).
RunQuality Quality(const std::vector<std::pair<int64_t, double>>& validations, double target,
                   const std::function<double(int64_t)>& wall_time_at);

// The median of the finite values; NaN for none.
double Median(std::vector<double> values);

}  // namespace cfsnav::actor::eval
