// Fuzzes what a process does with its config before anything runs: the text of a --config file
// and its --set overrides, through ResolveConfig (parse, overrides, validation), the code every
// binary's main goes through. Input: the config text, then optionally a NUL byte and the
// overrides, one per line. Any outcome is fine but a crash, a leak, a hang or an error that is
// not one line naming its place.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "common/config/config_cli.h"
#include "common/config/config_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string_view text = input.substr(0, nul);
  cfsnav::CommonFlags flags;
  if (nul != std::string_view::npos) {
    std::string_view rest = input.substr(nul + 1);
    while (!rest.empty()) {
      const std::size_t eol = rest.find('\n');
      flags.overrides.emplace_back(rest.substr(0, eol));
      rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
    }
  }
  const auto config = cfsnav::ResolveConfig(flags, [&] { return cfsnav::ParseConfigText(text, "<fuzz>"); });
  if (!config.ok()) {
    const std::string& message = config.status().message();
    if (message.empty() || message.find('\n') != std::string::npos) std::abort();  // one line, always
  }
  return 0;
}
