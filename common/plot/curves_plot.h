// Training curves from a learner's metrics log (<run_dir>/metrics.jsonl, read line by line
// through common/metrics/metrics_record.h): ReadMetricsLog() keeps every top-level value by name;
// WriteCurves() draws the chosen ones against `update` as a grid of panels (OpenCV, PNG), the
// CFS mask's zero fractions together in one panel as in the paper's mask figure. Pure functions;
// thread-safe.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/util/status.h"

namespace cfsnav::plot {

// Column name -> values, one per line that has it (aligned with "update" where present).
using MetricsColumns = std::map<std::string, std::vector<std::pair<double, double>>>;  // (update, value)

// Lines that do not parse are skipped and counted in `*skipped` (a log cut by a crash).
Expected<MetricsColumns> ReadMetricsLog(const std::string& path, int* skipped = nullptr);

struct Panel {
  std::string title;
  std::vector<std::string> series;  // column names drawn together; a prefix ending in '*' matches all
};

// The panels of the training-curve figure: episode return, success rate, SPL, critic, actor and
// reconstruction losses, temperature, entropy, Q, and the CFS zero fractions.
std::vector<Panel> TrainingPanels();

Status WriteCurves(const MetricsColumns& columns, const std::vector<Panel>& panels, const std::string& title,
                   const std::string& path);

}  // namespace cfsnav::plot
