#include "bench/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace grader::bench {
namespace {

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default:
        // Control characters are not allowed in XML 1.0 text.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\t') out += c;
    }
  }
  return out;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

// A tick's text: 2000, 0.5, 1e-05 as a person writes them.
std::string tick_text(double v) {
  char text[32];
  if (v != 0 && (std::abs(v) >= 1e6 || std::abs(v) < 1e-3))
    std::snprintf(text, sizeof text, "%.0e", v);
  else
    std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// Colour-blind-safe (Okabe and Ito), each with 3:1 or more against white.
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#7a6a00", "#000000"};

struct Axis {
  double low = 0, high = 1;
  bool log = false;
  std::vector<double> ticks;  // in values
  double to_unit(double v) const {
    const double t = log ? std::log10(v) : v;
    return high > low ? (t - low) / (high - low) : 0.5;
  }
};

Axis make_axis(const std::vector<double>& values, bool log) {
  Axis axis;
  axis.log = log;
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (double v : values) {
    if (!std::isfinite(v) || (log && v <= 0)) continue;
    const double t = log ? std::log10(v) : v;
    low = std::min(low, t);
    high = std::max(high, t);
  }
  if (!std::isfinite(low)) low = 0, high = 1;
  if (log) {
    low = std::floor(low);
    high = std::ceil(high);
    if (high <= low) high = low + 1;
    for (double e = low; e <= high + 1e-9; ++e) axis.ticks.push_back(std::pow(10.0, e));
  } else {
    if (low > 0 && low < high * 0.5) low = 0;  // from zero where zero is near
    if (high <= low) high = low + 1;
    axis.ticks = nice_ticks(low, high + (high - low) * 0.04);  // room above the highest point
    low = axis.ticks.front();
    high = axis.ticks.back();
  }
  axis.low = low;
  axis.high = high;
  return axis;
}

}  // namespace

std::vector<double> nice_ticks(double low, double high, int count) {
  if (!(high > low)) high = low + 1;
  const double raw = (high - low) / std::max(1, count - 1);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) {
      step = m * power;
      break;
    }
  std::vector<double> ticks;
  const double first = std::floor(low / step + 1e-9) * step;
  for (double t = first; t < high + step * 0.999; t += step) ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  if (ticks.size() < 2) ticks.push_back(first + step);
  return ticks;
}

std::optional<Affine> fit_affine(const std::vector<std::pair<double, double>>& points) {
  const double n = static_cast<double>(points.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : points) sx += x, sy += y, sxx += x * x, sxy += x * y;
  const double d = n * sxx - sx * sx;
  if (points.size() < 2 || std::abs(d) < 1e-12 * std::max(1.0, sxx * n)) return std::nullopt;
  const double b = (n * sxy - sx * sy) / d;
  return Affine{(sy - b * sx) / n, b};
}

std::string svg(const Plot& plot) {
  const double left = 78, right = 200, top = 44, bottom = 58;  // margins; the legend on the right
  const double w = plot.width - left - right, h = plot.height - top - bottom;
  std::vector<double> xs, ys;
  for (const PlotSeries& s : plot.series)
    for (const auto& [x, y] : s.points) xs.push_back(x), ys.push_back(y);
  for (const PlotLevel& l : plot.levels) ys.push_back(l.y);
  const Axis ax = make_axis(xs, plot.log_x), ay = make_axis(ys, plot.log_y);
  auto X = [&](double v) { return left + w * ax.to_unit(v); };
  auto Y = [&](double v) { return top + h * (1 - ay.to_unit(v)); };
  auto drawn = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!plot.log_x || x > 0) && (!plot.log_y || y > 0);
  };
  std::string o;
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(plot.width) + "\" height=\"" +
       std::to_string(plot.height) + "\" viewBox=\"0 0 " + std::to_string(plot.width) + " " +
       std::to_string(plot.height) + "\" role=\"img\" aria-labelledby=\"t d\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o += "<title id=\"t\">" + escape(plot.title) + "</title>\n<desc id=\"d\">" + escape(plot.description) + "</desc>\n";
  o += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  o += "<text x=\"" + number(left) + "\" y=\"24\" font-size=\"15\" font-weight=\"bold\" fill=\"#1f2328\">" +
       escape(plot.title) + "</text>\n";
  // The grid and the ticks.
  for (double t : ax.ticks) {
    const double x = X(t);
    o += "<line x1=\"" + number(x) + "\" y1=\"" + number(top) + "\" x2=\"" + number(x) + "\" y2=\"" + number(top + h) +
         "\" stroke=\"#d0d7de\"/>\n";
    o += "<text x=\"" + number(x) + "\" y=\"" + number(top + h + 16) + "\" text-anchor=\"middle\" fill=\"#1f2328\">" +
         escape(tick_text(t)) + "</text>\n";
  }
  for (double t : ay.ticks) {
    const double y = Y(t);
    o += "<line x1=\"" + number(left) + "\" y1=\"" + number(y) + "\" x2=\"" + number(left + w) + "\" y2=\"" + number(y) +
         "\" stroke=\"#d0d7de\"/>\n";
    o += "<text x=\"" + number(left - 6) + "\" y=\"" + number(y + 4) + "\" text-anchor=\"end\" fill=\"#1f2328\">" +
         escape(tick_text(t)) + "</text>\n";
  }
  o += "<rect x=\"" + number(left) + "\" y=\"" + number(top) + "\" width=\"" + number(w) + "\" height=\"" + number(h) +
       "\" fill=\"none\" stroke=\"#57606a\"/>\n";
  o += "<text x=\"" + number(left + w / 2) + "\" y=\"" + number(plot.height - 16.0) +
       "\" text-anchor=\"middle\" fill=\"#1f2328\">" + escape(plot.x_label) + "</text>\n";
  o += "<text transform=\"translate(18 " + number(top + h / 2) + ") rotate(-90)\" text-anchor=\"middle\" fill=\"#1f2328\">" +
       escape(plot.y_label) + "</text>\n";
  for (const PlotLevel& l : plot.levels) {
    if (!drawn(ax.ticks.front(), l.y)) continue;
    const double y = Y(l.y);
    o += "<line x1=\"" + number(left) + "\" y1=\"" + number(y) + "\" x2=\"" + number(left + w) + "\" y2=\"" + number(y) +
         "\" stroke=\"#57606a\" stroke-dasharray=\"2 3\"/>\n";
    o += "<text x=\"" + number(left + w - 4) + "\" y=\"" + number(y - 4) + "\" text-anchor=\"end\" fill=\"#57606a\">" +
         escape(l.label) + "</text>\n";
  }
  // The series, and the legend beside the plot.
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    const PlotSeries& series = plot.series[s];
    const std::string colour = kColours[s % (sizeof kColours / sizeof kColours[0])];
    std::string path;
    for (const auto& [x, y] : series.points) {
      if (!drawn(x, y)) continue;
      if (!path.empty()) path += ' ';
      path += number(X(x));
      path += ',';
      path += number(Y(y));
    }
    if (series.line && !path.empty())
      o += "<polyline points=\"" + path + "\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"2\"" +
           (series.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
    for (std::size_t i = 0; i < series.points.size(); ++i) {
      const auto [x, y] = series.points[i];
      if (!drawn(x, y)) continue;
      if (series.markers)
        o += "<circle cx=\"" + number(X(x)) + "\" cy=\"" + number(Y(y)) + "\" r=\"3.5\" fill=\"" + colour + "\"/>\n";
      if (i < series.labels.size() && !series.labels[i].empty())
        o += "<text x=\"" + number(X(x) + 6) + "\" y=\"" + number(Y(y) - 6) + "\" fill=\"#1f2328\" font-size=\"11\">" +
             escape(series.labels[i]) + "</text>\n";
    }
    const double ly = top + 10 + 20.0 * static_cast<double>(s);
    if (series.line)
      o += "<line x1=\"" + number(left + w + 14) + "\" y1=\"" + number(ly) + "\" x2=\"" + number(left + w + 38) +
           "\" y2=\"" + number(ly) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"" +
           (series.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
    else
      o += "<circle cx=\"" + number(left + w + 26) + "\" cy=\"" + number(ly) + "\" r=\"3.5\" fill=\"" + colour + "\"/>\n";
    o += "<text x=\"" + number(left + w + 44) + "\" y=\"" + number(ly + 4) + "\" fill=\"#1f2328\">" +
         escape(series.name) + "</text>\n";
  }
  o += "</svg>\n";
  return o;
}

}  // namespace grader::bench
