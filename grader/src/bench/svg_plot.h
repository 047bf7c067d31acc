// The bench's curves as SVG pictures (`grader bench --plots DIR`): plain data in, one
// self-contained SVG document out (its own white background, so that it reads the same on a
// dark page; a <title> and a <desc> for a screen reader; every text escaped). No GL, no files.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace grader::bench {

struct PlotSeries {
  std::string name;                               // in the legend
  std::vector<std::pair<double, double>> points;  // (x, y), drawn in this order
  std::vector<std::string> labels;                // beside each point; empty: none
  bool line = true;                               // joined by a line (else points only)
  bool dashed = false;                            // an extrapolation, a model
  bool markers = true;
};

// A level across the plot (a time budget): dotted, labelled at its right end.
struct PlotLevel {
  double y = 0;
  std::string label;
};

struct Plot {
  std::string title;
  std::string description;  // what it shows and how it was measured, for <desc>
  std::string x_label, y_label;
  bool log_x = false, log_y = false;  // powers of ten; values <= 0 are left out
  std::vector<PlotSeries> series;
  std::vector<PlotLevel> levels;
  int width = 760, height = 420;
};

// The SVG document.
std::string svg(const Plot& plot);

// Round steps for an axis from `low` to `high` (about `count` of them: 1, 2 or 5 times a power
// of ten), the first at or below `low`, the last at or above `high`.
std::vector<double> nice_ticks(double low, double high, int count = 6);

// y = a + b x, by least squares over the points; nothing with fewer than two distinct x.
struct Affine {
  double a = 0, b = 0;
};
std::optional<Affine> fit_affine(const std::vector<std::pair<double, double>>& points);

}  // namespace grader::bench
