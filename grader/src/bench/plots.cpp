#include "bench/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <tuple>
#include <filesystem>
#include <fstream>
#include <ostream>

namespace grader::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string fixed(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// Time to grade a class against its size: the measured classes, the fitted line to 2,000
// students, and the budgets.
Plot class_size_plot(const json& scaling) {
  Plot plot;
  const std::string task = scaling["task"].get<std::string>();
  plot.title = task + ": time to grade a class, one machine (" + std::to_string(scaling["workers"].get<int>()) +
               " workers)";
  plot.x_label = "students in the class (each a distinct program)";
  plot.y_label = "seconds, grade from start to end";
  PlotSeries measured{"measured", {}, {}, true, false, true};
  for (const json& p : scaling["classes"])
    measured.points.emplace_back(p["students"].get<double>(), p["seconds"].get<double>());
  plot.series.push_back(measured);
  std::string fitted_words = "no line fits";
  if (scaling.contains("fit")) {
    const Affine fit{scaling["fit"]["seconds"].get<double>(), scaling["fit"]["seconds_per_student"].get<double>()};
    PlotSeries line{"fit: " + fixed(fit.a, 1) + " s + " + fixed(fit.b * 1000, 1) + " ms each", {}, {}, true, true,
                    false};
    for (double n = 0; n <= kLargestClass; n += kLargestClass / 20) line.points.emplace_back(n, fit.a + fit.b * n);
    plot.series.push_back(line);
    fitted_words = "the line fitted to them is " + fixed(fit.a, 1) + " s plus " + fixed(fit.b * 1000, 1) +
                   " ms a student, " + fixed(fit.a + fit.b * kLargestClass, 0) + " s for 2000 students";
    // A budget is drawn where the curve comes near it (a level far above flattens the curve); the
    // description says them all.
    const double top = std::max(fit.a + fit.b * kLargestClass, measured.points.empty() ? 0.0 : measured.points.back().second);
    for (double budget : kBudgets)
      if (const std::optional<double> n = class_within(fit, budget)) {
        fitted_words += "; within " + fixed(budget / 60, 0) + " min: up to " + fixed(*n, 0) + " students";
        if (budget <= 1.5 * top)
          plot.levels.push_back({budget, fixed(budget / 60, 0) + " min: up to " + fixed(*n, 0) + " students"});
      }
  }
  plot.description = "Wall time of grader grade (report.html and pictures, Mesa's shader cache off) over classes of " +
                     std::to_string(measured.points.size()) + " sizes on one machine; " + fitted_words + ".";
  return plot;
}

// A plot of a task's sweep, titled and with its axes named.
Plot sweep_plot(const json& sweep, const std::string& what, std::string x_label, std::string y_label) {
  Plot plot;
  plot.title = sweep["task"].get<std::string>() + ": " + what;
  plot.x_label = std::move(x_label);
  plot.y_label = std::move(y_label);
  return plot;
}

// Misjudged samples (mistakes missed, right work failed, other verdicts off) against the time
// per submission, one point per sweep setting.
Plot error_plot(const json& sweep) {
  Plot plot = sweep_plot(sweep, "speed against error, one point per setting",
                         "ms per submission (check of every sample, cache warm)", "samples misjudged");
  PlotSeries points{"sweep points", {}, {}, false, false, true};
  for (const json& p : sweep["points"]) {
    const double wrong = p["mistakes_missed"].get<double>() + p["correct_failed"].get<double>() +
                         p["other_mismatches"].get<double>();
    points.points.emplace_back(p["ms_per_submission"].get<double>(), wrong);
    points.labels.push_back(p["axis"].get<std::string>() == "default" ? "the task's own"
                                                                       : p["value"].get<std::string>());
  }
  plot.series.push_back(points);
  plot.description = "Each of the " + std::to_string(points.points.size()) +
                     " settings of the sweep verified with an empty render cache and timed over the samples: "
                     "how many samples it misjudges against how long a submission takes.";
  return plot;
}

// Time per submission against the resolution, each point labelled with what it misjudges.
Plot resolution_plot(const json& sweep) {
  Plot plot = sweep_plot(sweep, "time against resolution", "resolution, pixels a side", "ms per submission");
  plot.log_x = true;
  std::vector<std::tuple<double, double, std::string>> rows;  // pixels, ms, what it misjudges
  for (const json& p : sweep["points"]) {
    const std::string axis = p["axis"].get<std::string>();
    if (axis != "resolution" && axis != "default") continue;
    const double px = axis == "default" ? sweep["resolution"].get<double>() : std::atof(p["value"].get<std::string>().c_str());
    const int missed = p["mistakes_missed"].get<int>(), failed = p["correct_failed"].get<int>();
    rows.emplace_back(px, p["ms_per_submission"].get<double>(),
                      missed + failed == 0 ? "loses nothing"
                                           : std::to_string(missed) + " missed, " + std::to_string(failed) + " failed");
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
  PlotSeries series{"ms per submission", {}, {}, true, false, true};
  for (const auto& [px, ms, label] : rows) {
    series.points.emplace_back(px, ms);
    series.labels.push_back(label);
  }
  plot.series.push_back(series);
  plot.description = "The sweep's resolutions and the task's own, each verified and timed: the time per submission, "
                     "each point labelled with the mistakes it misses and the right samples it fails.";
  return plot;
}

bool has_resolutions(const json& sweep) {
  for (const json& p : sweep["points"])
    if (p["axis"] == "resolution") return true;
  return false;
}

}  // namespace

std::optional<double> class_within(const Affine& fit, double budget) {
  if (!(fit.b > 0) || budget <= fit.a) return std::nullopt;
  return std::floor((budget - fit.a) / fit.b);
}

std::vector<std::pair<std::string, Plot>> plots_of(const json& result) {
  std::vector<std::pair<std::string, Plot>> out;
  if (result.contains("scaling"))
    for (const json& s : result["scaling"]) out.emplace_back(s["task"].get<std::string>() + "-class-size.svg", class_size_plot(s));
  if (result.contains("sweep"))
    for (const json& s : result["sweep"]) {
      if (s["points"].empty()) continue;
      out.emplace_back(s["task"].get<std::string>() + "-time-vs-error.svg", error_plot(s));
      if (has_resolutions(s))
        out.emplace_back(s["task"].get<std::string>() + "-time-vs-resolution.svg", resolution_plot(s));
    }
  return out;
}

Result<void> write_plots(const json& result, const std::string& dir, std::ostream& out) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fail("cannot make the plots folder '" + dir + "': " + ec.message());
  const auto plots = plots_of(result);
  if (plots.empty()) {
    out << "plots: this run measured no curve to draw (--scaling draws the class size, --sweep resolution the "
           "others)\n";
    return {};
  }
  for (const auto& [name, plot] : plots) {
    const fs::path file = fs::path(dir) / name;
    std::ofstream o(file, std::ios::binary);
    o << svg(plot);
    o.close();
    if (!o) return fail("cannot write the plot '" + file.string() + "'");
    out << "plot: " << file.string() << "\n";
  }
  return {};
}

}  // namespace grader::bench
