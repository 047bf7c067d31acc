// `grader bench --plots`: the SVG pictures of the curves (bench/svg_plot.h) and which curves a
// result draws (bench/plots.h). Plain data in, text out: no GL.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/plots.h"
#include "bench/svg_plot.h"
#include "support/temp_folder.h"

namespace grader::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(SvgPlot, DrawsEverySeriesPointAndLevelAndEscapesEveryText) {
  Plot plot;
  plot.title = "phong </title><script>alert(1)</script> & co";
  plot.description = "a \"quoted\" description\x01";
  plot.x_label = "students";
  plot.y_label = "seconds";
  plot.series.push_back({"measured <b>", {{25, 3}, {50, 5}, {100, 9}}, {"a", "", "c&d"}, true, false, true});
  plot.series.push_back({"fitted", {{0, 1}, {2000, 161}}, {}, true, true, false});
  plot.levels.push_back({60, "1 min"});
  const std::string s = svg(plot);
  EXPECT_EQ(s.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
  EXPECT_EQ(s.find("<script"), std::string::npos);
  EXPECT_EQ(s.find("<b>"), std::string::npos);
  EXPECT_NE(s.find("&lt;/title&gt;&lt;script&gt;alert(1)&lt;/script&gt; &amp; co"), std::string::npos);
  EXPECT_NE(s.find("a &quot;quoted&quot; description</desc>"), std::string::npos);  // no control character
  EXPECT_NE(s.find("c&amp;d"), std::string::npos);
  EXPECT_EQ(count(s, "<polyline"), 2u);
  EXPECT_EQ(count(s, "<circle"), 3u);  // the fitted line has no markers
  EXPECT_EQ(count(s, "stroke-dasharray=\"6 4\""), 2u);  // the fitted line and its legend entry
  EXPECT_NE(s.find(">1 min</text>"), std::string::npos);
  EXPECT_NE(s.find(">2000</text>"), std::string::npos);  // a tick at the end of the x axis
  EXPECT_NE(s.find("fill=\"#ffffff\""), std::string::npos);  // its own background
}

TEST(SvgPlot, ALogarithmicAxisLeavesOutWhatItCannotShow) {
  Plot plot;
  plot.log_x = true;
  plot.series.push_back({"ms", {{0, 5}, {32, 10}, {128, 40}, {-1, 3}, {NAN, 2}}, {}, true, false, true});
  const std::string s = svg(plot);
  EXPECT_EQ(count(s, "<circle"), 2u);
  EXPECT_NE(s.find(">10</text>"), std::string::npos);
  EXPECT_NE(s.find(">1000</text>"), std::string::npos);
  EXPECT_EQ(s.find("nan"), std::string::npos);
  EXPECT_EQ(s.find("inf"), std::string::npos);
}

TEST(SvgPlot, TicksAreRoundAndCoverTheRange) {
  EXPECT_EQ(nice_ticks(0, 2000), (std::vector<double>{0, 500, 1000, 1500, 2000}));
  const std::vector<double> t = nice_ticks(0.3, 7.2);
  EXPECT_LE(t.front(), 0.3);
  EXPECT_GE(t.back(), 7.2);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 2.0);
  EXPECT_GE(nice_ticks(5, 5).size(), 2u);
}

TEST(SvgPlot, ALineIsFittedToTwoOrMoreSizes) {
  const std::optional<Affine> fit = fit_affine({{25, 3.25}, {50, 4.5}, {100, 7}, {200, 12}});
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->a, 2.0, 1e-9);
  EXPECT_NEAR(fit->b, 0.05, 1e-12);
  EXPECT_FALSE(fit_affine({{25, 3}}));
  EXPECT_FALSE(fit_affine({{25, 3}, {25, 4}}));
  EXPECT_EQ(class_within(*fit, 60), 1160.0);
  EXPECT_FALSE(class_within(*fit, 1.5));            // the start alone is over the budget
  EXPECT_FALSE(class_within(Affine{1, -0.1}, 60));  // no time a student: the line says nothing
}

json result_with(bool resolutions) {
  json sweep = {{"task", "phong"}, {"resolution", 128}, {"points", json::array()}};
  auto point = [](const char* axis, const char* value, double ms, int missed, int failed) {
    return json{{"axis", axis}, {"value", value}, {"ms_per_submission", ms}, {"mistakes_missed", missed},
                {"correct_failed", failed}, {"other_mismatches", 0}};
  };
  sweep["points"].push_back(point("default", "128 px, egl, all", 40, 0, 0));
  sweep["points"].push_back(point("scenes", "4 setups", 20, 1, 0));
  if (resolutions) {
    sweep["points"].push_back(point("resolution", "32 px", 12, 5, 2));
    sweep["points"].push_back(point("resolution", "256 px", 130, 0, 0));
  }
  json scaling = {{"task", "phong"}, {"workers", 2},
                  {"classes", {{{"students", 25}, {"seconds", 3.25}}, {{"students", 50}, {"seconds", 4.5}}}},
                  {"fit", {{"seconds", 2.0}, {"seconds_per_student", 0.05}}}};
  return json{{"scaling", {scaling}}, {"sweep", {sweep}}};
}

class Plots : public grader::support::TempFolderTest {};

TEST_F(Plots, AResultDrawsTheCurvesItMeasured) {
  const auto all = plots_of(result_with(true));
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].first, "phong-class-size.svg");
  EXPECT_EQ(all[1].first, "phong-time-vs-error.svg");
  EXPECT_EQ(all[2].first, "phong-time-vs-resolution.svg");
  // The class-size curve: the measured classes, the line to 2000 students, the budgets read off it.
  const std::string size = svg(all[0].second);
  EXPECT_NE(size.find("fit: 2.0 s + 50.0 ms each"), std::string::npos);
  EXPECT_NE(size.find(">1 min: up to 1160 students</text>"), std::string::npos);
  // Ten minutes is far above the curve (102 s at 2000): said in the description, not drawn.
  EXPECT_EQ(size.find(">10 min: up to 11960 students</text>"), std::string::npos);
  EXPECT_NE(size.find("within 10 min: up to 11960 students"), std::string::npos);
  EXPECT_NE(size.find("102 s for 2000 students"), std::string::npos);
  // The resolution curve: in order of size, each point saying what it misjudges.
  const PlotSeries& by_size = all[2].second.series.front();
  ASSERT_EQ(by_size.points.size(), 3u);
  EXPECT_EQ(by_size.points[0].first, 32);
  EXPECT_EQ(by_size.points[1].first, 128);
  EXPECT_EQ(by_size.labels[0], "5 missed, 2 failed");
  EXPECT_EQ(by_size.labels[1], "loses nothing");
  // Speed against error: every setting, the task's own named so.
  const PlotSeries& error = all[1].second.series.front();
  ASSERT_EQ(error.points.size(), 4u);
  EXPECT_EQ(error.labels[0], "the task's own");
  EXPECT_EQ(error.points[2], (std::pair<double, double>{12, 7}));
  EXPECT_EQ(plots_of(result_with(false)).size(), 2u);
  EXPECT_TRUE(plots_of(json::object()).empty());
}

TEST_F(Plots, TheyAreWrittenIntoTheFolderAndAFolderThatCannotBeIsAProblemThatNamesIt) {
  std::ostringstream said;
  ASSERT_TRUE(write_plots(result_with(true), (dir_ / "plots").string(), said));
  for (const char* name : {"phong-class-size.svg", "phong-time-vs-error.svg", "phong-time-vs-resolution.svg"}) {
    EXPECT_TRUE(fs::exists(dir_ / "plots" / name)) << name;
    EXPECT_NE(said.str().find(name), std::string::npos) << said.str();
  }
  std::ofstream(dir_ / "a file") << "x";
  const Result<void> refused = write_plots(result_with(true), (dir_ / "a file" / "plots").string(), said);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("a file"), std::string::npos) << refused.error().message;
  std::ostringstream nothing;
  ASSERT_TRUE(write_plots(json::object(), (dir_ / "none").string(), nothing));
  EXPECT_NE(nothing.str().find("no curve to draw"), std::string::npos);
}

}  // namespace
}  // namespace grader::bench
