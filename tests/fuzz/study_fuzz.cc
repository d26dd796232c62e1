// Fuzzes the files of a study and its run directories that a person or a crash may have
// written: the study file (ParseStudy: text format and every check), the lines of a run's
// eval.jsonl (ParseValidationLine), and those of its cfs_masks.jsonl (MetricsRecord::Parse,
// then MaskSnapshotOf: cfsnav-plot's mask image), and a run's kept result (ParseRunResult, then
// the study's statistics and report over it: study_aggregate.h, study_report.h). Input: a first
// byte choosing which (0xF0 and above: a kept result; else modulo 3: a study, eval lines, mask
// lines), then the text. Any outcome is fine but a crash, a leak, a hang or an error that is not
// one line; a mask line that reads writes back to the same snapshot; a result that reads gives
// success intervals inside [0, 100].
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "actor/eval/study.h"
#include "actor/eval/study_aggregate.h"
#include "actor/eval/study_report.h"
#include "common/metrics/mask_log.h"
#include "common/metrics/validation_log.h"

namespace {

void OneLine(const cfsnav::Status& status) {
  if (!status.ok() && (status.message().empty() || status.message().find('\n') != std::string::npos)) std::abort();
}

// A kept result of method "A", seed 1, in a study of A against a baseline "B" whose seeds 1 and
// 2 are the same result: the statistics and the report over whatever it holds.
void KeptResult(std::string_view text) {
  using namespace cfsnav::actor::eval;
  const auto r = ParseRunResult(text, "<fuzz>", "A", 1);
  OneLine(r.status());
  if (!r.ok()) return;
  Study study;
  study.set_name("fuzz");
  for (const char* label : {"A", "B"}) study.add_method()->set_label(label);
  study.add_seeds(1);
  study.add_seeds(2);
  study.mutable_statistics()->set_min_seeds_for_verdict(2);
  EvalSuite suite;
  auto* table = suite.add_table();
  for (const StudyScenarioResult& s : r->scenario()) table->add_column()->set_scenario(s.scenario());
  if (table->column_size() == 0) return;
  std::vector<StudyRunResult> results = {*r};
  for (uint64_t seed : {1, 2}) {
    StudyRunResult b = *r;
    b.set_method("B");
    b.set_seed(seed);
    results.push_back(b);
  }
  const auto a = Aggregate(study, suite, results);
  OneLine(a.status());
  if (!a.ok()) return;
  for (const ScenarioAggregate& scenario : a->scenarios) {
    for (const MethodAggregate& m : scenario.methods) {
      if (m.success.n > 0 && !(m.success.low >= 0 && m.success.high <= 100)) std::abort();
    }
  }
  if (ReportMarkdown(study, suite, *a).empty() || ReportJson(study, results, *a).empty()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] >= 0xF0) {
    KeptResult(text);
    return 0;
  }
  if (data[0] % 3 == 0) {
    OneLine(cfsnav::actor::eval::ParseStudy(text, "<fuzz>").status());
    return 0;
  }
  std::string_view rest = text;
  while (!rest.empty()) {
    const std::size_t eol = rest.find('\n');
    const std::string_view line = rest.substr(0, eol);
    if (data[0] % 3 == 1) {
      const auto v = cfsnav::metrics::ParseValidationLine(line);
      OneLine(v.status());
      if (v.ok() && v->ToRecord().ToJson().empty()) std::abort();
    } else if (const auto record = cfsnav::metrics::MetricsRecord::Parse(line); record.ok()) {
      const auto snapshot = cfsnav::metrics::MaskSnapshotOf(*record);
      OneLine(snapshot.status());
      if (snapshot.ok()) {
        const auto again = cfsnav::metrics::MetricsRecord::Parse(cfsnav::metrics::MaskRecord(*snapshot).ToJson());
        if (!again.ok()) std::abort();
        const auto back = cfsnav::metrics::MaskSnapshotOf(*again);
        if (!back.ok() || back->update != snapshot->update || back->masks.size() != snapshot->masks.size())
          std::abort();
      }
    }
    rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
  }
  return 0;
}
