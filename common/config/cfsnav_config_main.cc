// cfsnav-config: check or print a configuration, through exactly the code every other binary
// uses to load one.
//   cfsnav-config check FILE [--set path=value ...]   validate; exit 0, or 2 with one error line
//   cfsnav-config print FILE [--set path=value ...]   print the effective config (all fields)
#include <iostream>

#include "common/config/config_cli.h"
#include "common/config/config_text.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  FlagParser parser("cfsnav-config", "Validate (check) or print the effective config (print).");
  CommonFlags common;
  AddCommonFlags(&parser, &common);
  std::vector<std::string> positional;
  parser.AllowPositional(&positional, "check|print FILE");
  if (Status s = parser.Parse(argc, argv); !s.ok()) {
    std::cerr << s.message() << "\n";
    return kExitBadInput;
  }
  if (parser.help_requested()) {
    std::cout << parser.Usage();
    return 0;
  }
  if (positional.empty() || (positional[0] != "check" && positional[0] != "print") || positional.size() > 2 ||
      (positional.size() == 2 && !common.config_path.empty())) {
    std::cerr << "usage: cfsnav-config check|print FILE [--set path=value ...] (see --help)\n";
    return kExitBadInput;
  }
  if (positional.size() == 2) common.config_path = positional[1];
  const auto cfg = ResolveConfig(common);
  if (!cfg.ok()) {
    std::cerr << cfg.status().message() << "\n";
    return ExitCodeFor(cfg.status());
  }
  if (positional[0] == "print" || common.print_config) {
    std::cout << EffectiveConfigText(*cfg);
  } else {
    std::cout << common.config_path << ": OK\n";
  }
  return 0;
}
