// Fuzzes the files of a study and its run directories that a person or a crash may have
// written: the study file (ParseStudy: text format and every check), the lines of a run's
// eval.jsonl (ParseValidationLine), and those of its cfs_masks.jsonl (MetricsRecord::Parse,
// then MaskSnapshotOf: cfsnav-plot's mask image). Input: a first byte choosing which (modulo 3:
// a study, eval lines, mask lines), then the text. Any outcome is fine but a crash, a leak, a
// hang or an error that is not one line; a mask line that reads writes back to the same
// snapshot.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "actor/eval/study.h"
#include "common/metrics/mask_log.h"
#include "common/metrics/validation_log.h"

namespace {

void OneLine(const cfsnav::Status& status) {
  if (!status.ok() && (status.message().empty() || status.message().find('\n') != std::string::npos)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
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
