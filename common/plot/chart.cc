#include "common/plot/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/util/subprocess.h"

namespace cfsnav::plot {
namespace {

constexpr const char* kPalette[] = {"1f77b4", "ff7f0e", "2ca02c", "d62728", "9467bd",
                                    "8c564b", "e377c2", "7f7f7f", "bcbd22", "17becf"};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

std::string Color(int index, const char* alpha = "") {
  return std::string("'#") + alpha + kPalette[((index % kPaletteSize) + kPaletteSize) % kPaletteSize] + "'";
}

// A gnuplot string literal.
std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c == '\n' ? ' ' : c);
  }
  return out + "\"";
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

struct Extent {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void Add(double v, bool log) {
    if (!std::isfinite(v) || (log && v <= 0)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

std::string TickFormat(const Ticks& t, bool log) {
  if (log) return "%g";
  const double big = std::max(std::fabs(t.lo), std::fabs(t.hi));
  return t.step >= 1 && big < 1e7 ? "%.0f" : "%g";
}

// `set ?range`, `set ?tics` and the log scale of one axis.
void AxisCommands(const char* name, const Axis& axis, Extent extent, std::ostream& out) {
  out << "set " << name << "label " << Quote(axis.label) << "\n";
  if (axis.fixed) extent = {axis.lo, axis.hi};
  if (extent.empty()) extent = axis.log ? Extent{1, 10} : Extent{0, 1};
  if (axis.log) {
    const Ticks t = DecadeTicks(extent.lo, extent.hi);
    out << "set logscale " << name << " 10\n"
        << "set " << name << "range [" << Number(t.lo) << ":" << Number(t.hi) << "]\n"
        << "set " << name << "tics " << Number(t.lo) << ", 10, " << Number(t.hi) << " format \"%g\"\n";
    return;
  }
  const Ticks t =
      axis.fixed ? Ticks{axis.lo, axis.hi, LinearTicks(axis.lo, axis.hi).step} : LinearTicks(extent.lo, extent.hi);
  out << "set " << name << "range [" << Number(t.lo) << ":" << Number(t.hi) << "]\n"
      << "set " << name << "tics " << Number(t.lo) << ", " << Number(t.step) << ", " << Number(t.hi) << " format \""
      << TickFormat(t, false) << "\"\n";
}

Status CheckLengths(const std::string& what, const std::string& name, std::size_t expected,
                    std::initializer_list<std::size_t> sizes) {
  for (std::size_t n : sizes) {
    if (n != expected) {
      return InvalidArgument("chart: " + what + " \"" + name + "\" has " + std::to_string(n) + " values where " +
                             std::to_string(expected) + " were expected");
    }
  }
  return Status::Ok();
}

// Evenly spaced and increasing (at least one value).
Status CheckGrid(const char* axis, const std::vector<double>& v) {
  if (v.empty()) return InvalidArgument(std::string("chart: a heatmap without ") + axis + " values");
  for (std::size_t i = 1; i < v.size(); ++i) {
    const double step = v[1] - v[0], gap = v[i] - v[i - 1];
    if (!(step > 0) || std::fabs(gap - step) > 1e-6 * std::max(1.0, std::fabs(step))) {
      return InvalidArgument(std::string("chart: a heatmap's ") + axis + " values are not evenly spaced at " +
                             Number(v[i - 1]) + ", " + Number(v[i]));
    }
  }
  return Status::Ok();
}

// A heatmap panel's data block, colour bar and axes; its plot clause into `plots`.
Status HeatmapScript(const Panel& p, const std::string& block, std::vector<std::string>* plots, std::ostream& out) {
  const Heatmap& h = *p.heatmap;
  CFSNAV_RETURN_IF_ERROR(CheckGrid("x", h.x));
  CFSNAV_RETURN_IF_ERROR(CheckGrid("y", h.y));
  CFSNAV_RETURN_IF_ERROR(CheckLengths("heatmap", h.label, h.y.size(), {h.z.size()}));
  for (const std::vector<double>& row : h.z)
    CFSNAV_RETURN_IF_ERROR(CheckLengths("heatmap", h.label, h.x.size(), {row.size()}));
  if (!(h.lo < h.hi)) return InvalidArgument("chart: heatmap \"" + h.label + "\" has an empty colour range");
  out << block << " << EOD\n";
  for (std::size_t c = 0; c < h.x.size(); ++c) {
    for (std::size_t r = 0; r < h.y.size(); ++r)
      out << Number(h.x[c]) << " " << Number(h.y[r]) << " " << Number(h.z[r][c]) << "\n";
    out << "\n";
  }
  out << "EOD\n"
      << "set palette defined (0 '#ffffff', 1 '#08306b')\nset cbrange [" << Number(h.lo) << ":" << Number(h.hi)
      << "]\nset cblabel " << Quote(h.label) << "\nset colorbox\nunset grid\n";
  // Whole cells: the range reaches half a step past the first and last centres; the ticks are
  // the 1-2-5 ones of the centres' span (those outside the range are not drawn).
  const auto cells = [&out](const char* name, const Axis& axis, const std::vector<double>& v) {
    const double half = v.size() > 1 ? (v[1] - v[0]) / 2 : 0.5;
    const Ticks t = LinearTicks(v.front(), v.back());
    out << "set " << name << "label " << Quote(axis.label) << "\nset " << name << "range [" << Number(v.front() - half)
        << ":" << Number(v.back() + half) << "]\nset " << name << "tics " << Number(t.lo) << ", " << Number(t.step)
        << ", " << Number(t.hi) << " format \"" << TickFormat(t, false) << "\"\n";
  };
  cells("x", p.x, h.x);
  cells("y", p.y, h.y);
  plots->push_back(block + " using 1:2:3 with image notitle");
  return Status::Ok();
}

// One panel's commands and data; `id` keeps its data blocks apart from the other panels'.
Status PanelScript(const Panel& p, int id, std::ostream& out) {
  out << "\n# panel " << id << ": " << p.title << "\n"
      << "set title " << Quote(p.title) << "\n"
      << "unset logscale\nunset label\nunset xtics\nunset ytics\nset xtics nomirror\nset ytics nomirror\n"
      << "unset colorbox\nset grid xtics ytics lc rgb '#dddddd' lw 1\n"
      // Below the panel: inside it, an opaque key hid the bars and curves under it.
      << "set key below horizontal font \",8\"\n";
  std::vector<std::string> plots;
  Extent x, y;
  const std::string prefix = "$p" + std::to_string(id);
  if (p.heatmap) {
    CFSNAV_RETURN_IF_ERROR(HeatmapScript(p, prefix + "h", &plots, out));
  } else if (!p.categories.empty()) {
    const std::size_t n = p.categories.size();
    const double group = 0.8, width = p.bars.empty() ? group : group / static_cast<double>(p.bars.size());
    const auto center = [&](std::size_t category, std::size_t series) {
      return static_cast<double>(category) - group / 2 + width * (static_cast<double>(series) + 0.5);
    };
    y.Add(0, p.y.log);
    for (std::size_t s = 0; s < p.bars.size(); ++s) {
      const BarSeries& b = p.bars[s];
      CFSNAV_RETURN_IF_ERROR(CheckLengths("bar series", b.name, n, {b.value.size()}));
      const bool whiskers = !b.low.empty() || !b.high.empty();
      if (whiskers) CFSNAV_RETURN_IF_ERROR(CheckLengths("bar series", b.name, n, {b.low.size(), b.high.size()}));
      const std::string block = prefix + "b" + std::to_string(s);
      out << block << " << EOD\n";
      for (std::size_t c = 0; c < n; ++c) {
        out << Number(center(c, s)) << " " << Number(b.value[c]);
        y.Add(b.value[c], p.y.log);
        if (whiskers) {
          out << " " << Number(b.low[c]) << " " << Number(b.high[c]);
          y.Add(b.low[c], p.y.log);
          y.Add(b.high[c], p.y.log);
        }
        out << "\n";
      }
      out << "EOD\n";
      const int color = b.color >= 0 ? b.color : static_cast<int>(s);
      plots.push_back(block + " using 1:2:(" + Number(width * 0.95) + ") with boxes fs solid 0.75 noborder lc rgb " +
                      Color(color) + " title " + Quote(b.name));
      if (whiskers) plots.push_back(block + " using 1:2:3:4 with yerrorbars pt 0 ps 0 lw 1.2 lc rgb '#333333' notitle");
    }
    for (std::size_t m = 0; m < p.markers.size(); ++m) {
      const Markers& mk = p.markers[m];
      CFSNAV_RETURN_IF_ERROR(CheckLengths("markers", mk.name, n, {mk.value.size()}));
      const std::string block = prefix + "m" + std::to_string(m);
      out << block << " << EOD\n";
      for (std::size_t c = 0; c < n; ++c) {
        out << Number(center(c, static_cast<std::size_t>(std::max(0, mk.bar_series)))) << " " << Number(mk.value[c])
            << "\n";
        y.Add(mk.value[c], p.y.log);
      }
      out << "EOD\n";
      static constexpr int kPointTypes[] = {9, 7, 5, 13};  // triangle, disc, square, diamond
      plots.push_back(block + " using 1:2 with points pt " + std::to_string(kPointTypes[m % 4]) +
                      " ps 1.4 lc rgb '#000000' title " + Quote(mk.name));
    }
    out << "set xrange [-0.5:" << Number(static_cast<double>(n) - 0.5) << "]\nset xtics (";
    for (std::size_t c = 0; c < n; ++c) out << (c ? ", " : "") << Quote(p.categories[c]) << " " << c;
    // Slanted when the names would run into each other: at this font about 60 characters fit
    // under a panel of the study's bar figure.
    std::size_t longest = 0;
    for (const std::string& name : p.categories) longest = std::max(longest, name.size());
    const bool slanted = n > 4 || longest * n > 60;
    out << ")" << (slanted ? " rotate by -25" : "") << "\nset xlabel " << Quote(p.x.label) << "\n";
    AxisCommands("y", p.y, y, out);
  } else {
    // The range follows the solid lines and bands, so that a faint raw series' spikes are
    // clipped rather than flattening its smoothing (as TensorBoard's outlier option does).
    Extent solid_y;
    bool any_solid = false;
    for (const Band& b : p.bands) {
      CFSNAV_RETURN_IF_ERROR(CheckLengths("band", b.name, b.x.size(), {b.low.size(), b.high.size()}));
      for (std::size_t i = 0; i < b.x.size(); ++i) {
        x.Add(b.x[i], p.x.log);
        solid_y.Add(b.low[i], p.y.log);
        solid_y.Add(b.high[i], p.y.log);
      }
      any_solid = any_solid || !b.x.empty();
    }
    for (const LineSeries& l : p.lines) {
      CFSNAV_RETURN_IF_ERROR(CheckLengths("series", l.name, l.x.size(), {l.y.size()}));
      for (std::size_t i = 0; i < l.x.size(); ++i) {
        x.Add(l.x[i], p.x.log);
        (l.faint ? y : solid_y).Add(l.y[i], p.y.log);
      }
      any_solid = any_solid || (!l.faint && !l.x.empty());
    }
    if (!any_solid) {
      solid_y.Add(y.lo, false);
      solid_y.Add(y.hi, false);
    }
    for (std::size_t b = 0; b < p.bands.size(); ++b) {
      const Band& band = p.bands[b];
      const std::string block = prefix + "band" + std::to_string(b);
      out << block << " << EOD\n";
      for (std::size_t i = 0; i < band.x.size(); ++i) {
        out << Number(band.x[i]) << " " << Number(band.low[i]) << " " << Number(band.high[i]) << "\n";
      }
      out << "EOD\n";
      const int color = band.color >= 0 ? band.color : static_cast<int>(b);
      plots.push_back(block + " using 1:2:3 with filledcurves fs transparent solid 0.22 noborder lc rgb " +
                      Color(color) + (band.name.empty() ? " notitle" : " title " + Quote(band.name)));
    }
    for (std::size_t s = 0; s < p.lines.size(); ++s) {
      const LineSeries& l = p.lines[s];
      const std::string block = prefix + "l" + std::to_string(s);
      out << block << " << EOD\n";
      for (std::size_t i = 0; i < l.x.size(); ++i) out << Number(l.x[i]) << " " << Number(l.y[i]) << "\n";
      out << "EOD\n";
      const int color = l.color >= 0 ? l.color : static_cast<int>(s);
      plots.push_back(block + " using 1:2 with " + (l.points ? "linespoints pt 7 ps 0.7 " : "lines ") +
                      (l.faint ? "lw 1 lc rgb " + Color(color, "b0") : "lw 2 lc rgb " + Color(color)) +
                      (l.name.empty() || l.faint ? " notitle" : " title " + Quote(l.name)));
    }
    AxisCommands("x", p.x, x, out);
    AxisCommands("y", p.y, solid_y, out);
  }
  if (plots.empty()) {
    out << "set label 1 \"no data\" at graph 0.5, 0.5 center\n";
    plots.push_back("NaN notitle");
  }
  out << "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) out << (i ? ", \\\n     " : "") << plots[i];
  out << "\n";
  return Status::Ok();
}

}  // namespace

Ticks LinearTicks(double lo, double hi) {
  if (!(hi > lo)) {
    const double pad = lo == 0 ? 1 : std::fabs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / 5;
  const double decade = std::pow(10, std::floor(std::log10(raw)));
  double step = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * decade;
    if (step >= raw) break;
  }
  return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step, step};
}

Ticks DecadeTicks(double lo, double hi) {
  const double a = std::floor(std::log10(lo) + 1e-9), b = std::ceil(std::log10(hi) - 1e-9);
  return {std::pow(10, a), std::pow(10, std::max(b, a + 1)), 10};
}

Expected<std::string> GnuplotScript(const Figure& f, const std::string& output) {
  if (f.panels.empty()) return InvalidArgument("chart: \"" + f.title + "\" has no panels");
  const bool svg = output.size() > 4 && output.substr(output.size() - 4) == ".svg";
  const int columns = std::max(1, std::min(f.columns, static_cast<int>(f.panels.size())));
  const int rows = (static_cast<int>(f.panels.size()) + columns - 1) / columns;
  const int title_height = f.title.empty() ? 0 : 30;
  const int width = columns * f.panel_width, height = rows * f.panel_height + title_height;
  std::ostringstream out;
  out << "# " << (f.title.empty() ? std::string("chart") : f.title) << ": written by cfsnav (common/plot/chart.h);"
      << " `gnuplot <this file>` redraws it\n"
      << "set terminal " << (svg ? "svg" : "pngcairo") << " size " << width << "," << height
      << " noenhanced font \"sans,9\" background rgb 'white'\n"
      << "set output " << Quote(output) << "\n"
      << "set style fill solid\nset border 3 lc rgb '#555555'\n"
      << "set multiplot layout " << rows << "," << columns;
  if (!f.title.empty()) out << " title " << Quote(f.title) << " font \",12\"";
  out << "\n";
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    CFSNAV_RETURN_IF_ERROR(PanelScript(f.panels[i], static_cast<int>(i), out));
  }
  out << "unset multiplot\nset output\n";
  return out.str();
}

Status WriteFigure(const Figure& f, const std::string& output) {
  CFSNAV_ASSIGN_OR_RETURN(const std::string script, GnuplotScript(f, output));
  const std::string script_path = output + ".gp";
  {
    std::ofstream file(script_path);
    file << script;
    if (!file.flush()) return InvalidArgument(script_path + ": cannot write the chart's script");
  }
  CFSNAV_ASSIGN_OR_RETURN(Subprocess gnuplot, Subprocess::Exec({"gnuplot", script_path}));
  std::vector<std::string> lines;
  while (gnuplot.ReadLines(&lines)) {
    Subprocess* const waiting[] = {&gnuplot};
    WaitForOutput(waiting, std::chrono::milliseconds(200));
  }
  CFSNAV_ASSIGN_OR_RETURN(const ExitStatus exit, gnuplot.Wait(std::chrono::seconds(60)));
  std::string said;
  for (const std::string& l : lines) said += (said.empty() ? "" : " | ") + l;
  if (exit.code == 127) {
    return FailedPrecondition("cannot run gnuplot (install gnuplot-nox: deploy/setup.sh): " + said);
  }
  if (!exit.clean()) return Internal("gnuplot " + script_path + " (" + exit.ToString() + "): " + said);
  return Status::Ok();
}

}  // namespace cfsnav::plot
