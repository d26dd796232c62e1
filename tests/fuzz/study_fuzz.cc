// Fuzzes the files a study run reads that a person or a crash may have written: the study file
// (ParseStudy: text format and every check) and the lines of a run's eval.jsonl
// (ParseValidationLine). Input: a first byte choosing which (even: a study, odd: lines), then
// the text. Any outcome is fine but a crash, a leak, a hang or an error that is not one line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "actor/eval/study.h"
#include "common/metrics/validation_log.h"

namespace {

void OneLine(const cfsnav::Status& status) {
  if (!status.ok() && (status.message().empty() || status.message().find('\n') != std::string::npos)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] % 2 == 0) {
    OneLine(cfsnav::actor::eval::ParseStudy(text, "<fuzz>").status());
    return 0;
  }
  std::string_view rest = text;
  while (!rest.empty()) {
    const std::size_t eol = rest.find('\n');
    const auto v = cfsnav::metrics::ParseValidationLine(rest.substr(0, eol));
    OneLine(v.status());
    if (v.ok() && v->ToRecord().ToJson().empty()) std::abort();
    rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
  }
  return 0;
}
