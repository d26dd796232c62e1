// Charts as people read them (ticks, grid, axis labels, legends), drawn by gnuplot: the one
// place that knows how a chart is drawn. A Figure is a grid of Panels; a panel holds line
// series (faint or solid), filled bands, grouped bars with error whiskers and point markers,
// on linear or log axes, or a heatmap (a value per cell of a regular grid, with a colour bar). WriteFigure writes the
// figure's gnuplot script beside the image
// (<image>.gp, with the data inline: it redraws the figure by itself and is the description
// tests read) and runs `gnuplot` on it (Debian's gnuplot-nox, cairo terminals) for PNG or SVG.
//
// Axis ranges and ticks are chosen here, not by gnuplot, so that the script states them:
// linear axes get 1-2-5 steps around the data, log axes whole decades. Pure functions but
// WriteFigure; thread-safe.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/util/status.h"

namespace cfsnav::plot {

struct LineSeries {
  std::string name;          // the legend's entry; empty: none
  std::vector<double> x, y;  // a non-finite y is a gap
  bool faint = false;        // drawn thin and translucent (the raw series under its smoothing)
  bool points = false;       // a marker at each point (few points: checkpoints)
  int color = -1;            // index into the palette; -1: the series' own (its position)
};

// A filled band between `low` and `high` over `x` (a confidence interval).
struct Band {
  std::string name;
  std::vector<double> x, low, high;
  int color = -1;
};

// One group of bars per category; in each group one bar per BarSeries, side by side.
struct BarSeries {
  std::string name;
  std::vector<double> value, low, high;  // per category; low/high: the whiskers (empty: none)
  int color = -1;
};
struct Markers {  // points drawn over bars at their category (and series') place
  std::string name;
  std::vector<double> value;  // per category; non-finite: none
  int bar_series = 0;         // which bar of the group they sit on
};

// Values on a regular grid drawn as colours, white at `lo` to dark blue at `hi` (the CFS mask
// over training: channels x updates). Cell centres x and y are evenly spaced and increasing
// (gaps in the data are non-finite values, drawn blank); z[row][column] is at (x[column],
// y[row]).
struct Heatmap {
  std::vector<double> x, y;
  std::vector<std::vector<double>> z;
  std::string label;  // the colour bar's
  double lo = 0, hi = 1;
};

struct Axis {
  std::string label;  // with its unit, e.g. "updates", "success (%)"
  bool log = false;   // base 10; non-positive values are left out
  // A fixed range instead of one around the data (lo < hi).
  bool fixed = false;
  double lo = 0, hi = 1;
};

struct Panel {
  std::string title;
  Axis x, y;
  std::vector<Band> bands;  // drawn first
  std::vector<LineSeries> lines;
  std::vector<std::string> categories;  // bar charts: the x axis is these
  std::vector<BarSeries> bars;
  std::vector<Markers> markers;
  std::optional<Heatmap> heatmap;  // drawn alone: with it, the panel holds nothing else
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  int columns = 3;                            // panels per row (fewer panels: as many)
  int panel_width = 460, panel_height = 300;  // pixels
};

// Ticks of an axis over [lo, hi]: the range widened to whole steps and the step (1, 2 or 5
// times a power of ten, about five intervals); for a log axis whole decades and a step of 10.
struct Ticks {
  double lo, hi, step;
};
Ticks LinearTicks(double lo, double hi);
Ticks DecadeTicks(double lo, double hi);  // lo > 0

// The script that draws `figure` into `output` (PNG or SVG by its extension).
Expected<std::string> GnuplotScript(const Figure& figure, const std::string& output);
// Writes <output>.gp and runs gnuplot on it; the error carries gnuplot's own message.
Status WriteFigure(const Figure& figure, const std::string& output);

}  // namespace cfsnav::plot
