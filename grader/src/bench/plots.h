// `grader bench --plots DIR`: the curves this run measured, drawn (bench/svg_plot.h) from its
// JSON result: per task, the time to grade a class against its size, extrapolated to 2,000
// students (--scaling), and the sweep's time against error and against resolution (--sweep).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/svg_plot.h"
#include "grader/grader.h"

namespace grader::bench {

// The class sizes the curve is drawn to, and the time budgets it is read against.
inline constexpr double kLargestClass = 2000;
inline constexpr double kBudgets[] = {60, 600};  // seconds: results within a minute, within ten

// The largest class that one machine grades within `budget` seconds, by the fitted line; none
// when the fit says nothing (no positive time per student).
std::optional<double> class_within(const Affine& fit, double budget);

// The plots a result holds data for: (file name, plot). `result` is run()'s JSON.
std::vector<std::pair<std::string, Plot>> plots_of(const nlohmann::json& result);

// Writes them into `dir` (made when missing), naming each file on `out`; a folder that cannot
// be written is a problem that names it.
Result<void> write_plots(const nlohmann::json& result, const std::string& dir, std::ostream& out);

}  // namespace grader::bench
