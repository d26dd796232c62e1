// cfsnav-plot: training curves of one or more runs (common/plot/curves_plot.h).
//   build/bin/cfsnav-plot --run-dir RUN [--run-dir RUN2 ...] [--out DIR] [--smoothing 0.6]
//       [--x updates|wall-time] [--format png|svg]
// Writes DIR/curves.png (every quantity, the runs overlaid), DIR/masks.png (the CFS masks'
// zero fractions) and, for runs with a cfs_masks.jsonl, DIR/mask_image.png (each mask's
// channels over training: common/plot/mask_image.h), each with its gnuplot script beside it
// (.gp).
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "common/metrics/metrics_log.h"
#include "common/metrics/run_layout.h"
#include "common/plot/curves_plot.h"
#include "common/plot/mask_image.h"
#include "common/util/flags.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  namespace fs = std::filesystem;
  FlagParser flags("cfsnav-plot", "Training curves from run directories' metrics.jsonl, as PNG or SVG.");
  std::vector<std::string> runs;
  std::string out = "runs/plots", x_axis = "updates", format = "png";
  plot::CurveOptions options;
  flags.AddRepeated("run-dir", &runs, "a run directory (repeat to overlay several)");
  flags.AddString("out", &out, "output directory (default runs/plots)");
  flags.AddDouble("smoothing", &options.smoothing, {0, 0.999}, "EMA weight, as TensorBoard's (default 0.6; 0: raw)");
  flags.AddString("x", &x_axis, "updates or wall-time (minutes, across resumes); default updates");
  flags.AddString("format", &format, "png or svg (default png)");
  const Status parsed = flags.Parse(argc, argv);
  const auto fail = [](const std::string& message) { return std::cerr << message << "\n", 2; };
  if (!parsed.ok()) return fail(parsed.message());
  if (flags.help_requested()) return std::cout << flags.Usage(), 0;
  if (runs.empty()) return fail("--run-dir is required (see --help)");
  if (x_axis != "updates" && x_axis != "wall-time")
    return fail("--x = \"" + x_axis + "\": must be updates or wall-time");
  if (format != "png" && format != "svg") return fail("--format = \"" + format + "\": must be png or svg");
  options.wall_time = x_axis == "wall-time";
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return fail("--out = " + out + ": " + ec.message());
  const std::vector<std::string> names = plot::RunNames(runs);
  std::vector<plot::RunLog> logs;
  std::vector<plot::MaskRun> masks;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string& run = runs[k];
    int skipped = 0;
    auto records = metrics::ReadMetricsLog(metrics::MetricsLogPath(run), &skipped);
    if (!records.ok()) return fail(records.status().message());
    if (skipped > 0) std::cerr << run << ": skipped " << skipped << " unreadable line(s)\n";
    logs.push_back({names[k], *std::move(records)});
    // The mask image's data, where the run has CFS (and its learner wrote the log).
    const std::string mask_log = metrics::MaskLogPath(run);
    if (!fs::exists(mask_log)) continue;
    auto snapshots = plot::ReadMaskLog(mask_log, &skipped);
    if (!snapshots.ok()) return fail(snapshots.status().message());
    if (skipped > 0) std::cerr << mask_log << ": skipped " << skipped << " unreadable line(s)\n";
    masks.push_back({logs.back().name, *std::move(snapshots)});
  }
  for (const auto& [file, figure] : {std::pair{"curves", plot::TrainingFigure(logs, options)},
                                     std::pair{"masks", plot::MaskFigure(logs, options)}}) {
    const std::string path = (fs::path(out) / (std::string(file) + "." + format)).string();
    if (Status s = plot::WriteFigure(figure, path); !s.ok()) return std::cerr << s.message() << "\n", 1;
    std::cout << "wrote " << path << "\n";
  }
  if (!masks.empty()) {
    const std::string path = (fs::path(out) / ("mask_image." + format)).string();
    if (Status s = plot::WriteFigure(plot::MaskImageFigure(masks), path); !s.ok()) {
      return std::cerr << s.message() << "\n", 1;
    }
    std::cout << "wrote " << path << "\n";
  }
  return 0;
}
