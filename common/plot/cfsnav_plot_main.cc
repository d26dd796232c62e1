// cfsnav-plot: training curves of one or more runs as PNG (common/plot/curves_plot.h).
//   build/bin/cfsnav-plot --run-dir DIR [--run-dir DIR2 ...] --out DIR
// Writes DIR/<run name>-curves.png per run. Exit 2 on a missing or unreadable log.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "common/plot/curves_plot.h"
#include "common/util/flags.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  namespace fs = std::filesystem;
  FlagParser flags("cfsnav-plot", "Training curves from a run directory's metrics.jsonl, as PNG.");
  std::vector<std::string> runs;
  std::string out = ".";
  flags.AddRepeated("run-dir", &runs, "a run directory (repeat for several)");
  flags.AddString("out", &out, "output directory (default .)");
  if (Status s = flags.Parse(argc, argv); !s.ok() || flags.help_requested()) {
    (s.ok() ? std::cout : std::cerr) << (s.ok() ? flags.Usage() : s.message() + "\n");
    return s.ok() ? 0 : 2;
  }
  if (runs.empty()) {
    std::cerr << "--run-dir is required (see --help)\n";
    return 2;
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    std::cerr << "--out = " << out << ": " << ec.message() << "\n";
    return 2;
  }
  for (const std::string& run : runs) {
    int skipped = 0;
    const std::string log = (fs::path(run) / "metrics.jsonl").string();
    auto columns = plot::ReadMetricsLog(log, &skipped);
    if (!columns.ok()) {
      std::cerr << columns.status().message() << "\n";
      return 2;
    }
    std::string name = fs::path(run).filename().string();
    if (name.empty()) name = fs::path(run).parent_path().filename().string();
    const std::string png = (fs::path(out) / (name + "-curves.png")).string();
    if (Status s = plot::WriteCurves(*columns, plot::TrainingPanels(), "run " + run, png); !s.ok()) {
      std::cerr << s.message() << "\n";
      return 2;
    }
    std::printf("%s: %zu lines -> %s%s\n", log.c_str(), columns->at("update").size(), png.c_str(),
                skipped > 0 ? (" (" + std::to_string(skipped) + " unreadable lines skipped)").c_str() : "");
  }
  return 0;
}
