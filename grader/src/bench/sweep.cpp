#include "bench/sweep.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <ostream>
#include <set>

#include "bench/child.h"
#include "checks/verify.h"
#include "engine/context.h"
#include "session/session.h"

namespace grader::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Point {
  std::string axis, value;
  spec::Task task;
  CheckOptions options;
  Environment environment;
};

// Verifies the task at one point, then times a check of every sample (the cache now warm).
Result<json> evaluate(const Point& point, const std::vector<runner::Sample>& samples) {
  return in_child(
      [&]() -> json {
        auto verified = runner::verify_task(point.task, samples, point.options, {});
        if (!verified) throw std::runtime_error(verified.error().message);
        int missed = 0, correct_failed = 0, other = 0, oracle_bad = 0;
        float worst_excess = 0;
        double worst_fraction = 0;
        json missed_names = json::array(), failed_names = json::array();
        for (const runner::VerifyRow& row : verified->rows) {
          const bool correct = row.sample.verdict == Verdict::pass;
          if (correct) {
            worst_excess = std::max(worst_excess, row.worst_excess);
            worst_fraction = std::max(worst_fraction, row.worst_fail_fraction);
          }
          if (row.outcome.matches) continue;
          if (correct) {
            ++correct_failed;
            failed_names.push_back(row.sample.name);
          } else if (row.sample.verdict == Verdict::fail) {
            ++missed;
            missed_names.push_back(row.sample.name);
          } else {
            ++other;
          }
        }
        json detected_by = json::array();
        double weakest = 1.0;
        std::string weakest_code;
        for (const runner::MistakeRow& row : verified->mistakes) {
          if (row.ok() && row.weakest_fail_fraction < weakest) {
            weakest = row.weakest_fail_fraction;
            weakest_code = row.mistake.code;
          }
          if (!row.ok()) {
            ++missed;
            missed_names.push_back(row.mistake.code);
          }
          json by = json::array();
          if (row.ok())
            for (const spec::SetupName& setup : row.detected_by) by.push_back(spec::setup_label(setup));
          detected_by.push_back(std::move(by));
        }
        if (weakest_code.empty()) weakest = 0;
        for (const runner::OracleRow& row : verified->oracle)
          if (!row.ok) ++oracle_bad;
        json setups = json::array();
        for (const spec::SetupName& setup : verified->setups) setups.push_back(spec::setup_label(setup));

        // Time per submission: every sample, the render cache warm from verifying.
        auto session = runner::Session::open(point.task, point.options);
        if (!session) throw std::runtime_error(session.error().message);
        (*session)->check(Submission{point.task.reference_dir, "", ""});
        double total = 0;
        std::size_t count = 0;
        std::vector<std::string> folders;
        for (const runner::Sample& s : samples)
          if (s.task == point.task.name) folders.push_back(s.folder);
        for (const spec::Mistake& m : point.task.mistakes) folders.push_back(m.folder);
        for (const std::string& folder : folders) {
          const auto start = std::chrono::steady_clock::now();
          (*session)->check(Submission{folder, "", ""});
          total += seconds_since(start);
          ++count;
        }
        return {{"ms_per_submission", count ? total * 1000 / static_cast<double>(count) : 0.0},
                {"timed_submissions", count},
                {"mistakes", verified->mistakes.size() + static_cast<std::size_t>(std::count_if(
                                                             verified->rows.begin(), verified->rows.end(),
                                                             [](const runner::VerifyRow& r) {
                                                               return r.sample.verdict == Verdict::fail;
                                                             }))},
                {"mistakes_missed", missed},
                {"missed", missed_names},
                {"correct",
                 std::count_if(verified->rows.begin(), verified->rows.end(),
                               [](const runner::VerifyRow& r) { return r.sample.verdict == Verdict::pass; })},
                {"correct_failed", correct_failed},
                {"failed", failed_names},
                {"other_mismatches", other},
                {"worst_excess_correct", worst_excess},
                {"worst_fail_fraction_correct", worst_fraction},
                {"oracle_failed", oracle_bad},
                {"weakest_detection", weakest},
                {"weakest_mistake", weakest_code},
                {"oracle_rows", verified->oracle.size()},
                {"setups", setups},
                {"detected_by", detected_by},
                {"renderer", verified->renderer}};
      },
      point.environment);
}

// The task with only the given setups.
spec::Task restricted(const spec::Task& task, const std::vector<std::string>& setups) {
  spec::Task out = task;
  out.scenes.clear();
  for (spec::Scene scene : task.scenes) {
    std::vector<std::string> lights;
    for (const std::string& light : scene.lights)
      if (std::find(setups.begin(), setups.end(), spec::setup_label(spec::SetupName{scene.name, light})) !=
          setups.end())
        lights.push_back(light);
    if (lights.empty()) continue;
    scene.lights = lights;
    out.scenes.push_back(std::move(scene));
  }
  return out;
}

}  // namespace

std::vector<std::string> smallest_detecting_set(const std::vector<std::string>& setups,
                                                const std::vector<std::vector<std::string>>& detected_by) {
  const std::size_t n = setups.size();
  std::vector<std::uint64_t> masks;
  for (const auto& by : detected_by) {
    std::uint64_t mask = 0;
    for (std::size_t s = 0; s < n && s < 64; ++s)
      if (std::find(by.begin(), by.end(), setups[s]) != by.end()) mask |= std::uint64_t{1} << s;
    if (mask != 0) masks.push_back(mask);
  }
  auto covers = [&](std::uint64_t chosen) {
    return std::all_of(masks.begin(), masks.end(), [&](std::uint64_t m) { return (m & chosen) != 0; });
  };
  std::uint64_t best = 0;
  if (n <= 20) {
    int best_count = std::numeric_limits<int>::max();
    for (std::uint64_t chosen = 0; chosen < (std::uint64_t{1} << n); ++chosen) {
      const int count = __builtin_popcountll(chosen);
      if (count < best_count && covers(chosen)) {
        best = chosen;
        best_count = count;
      }
    }
  } else {  // greedy: the setup that detects the most mistakes not yet detected
    std::vector<std::uint64_t> left = masks;
    while (!left.empty()) {
      std::size_t pick = 0, most = 0;
      for (std::size_t s = 0; s < n && s < 64; ++s) {
        const auto hits = static_cast<std::size_t>(
            std::count_if(left.begin(), left.end(), [&](std::uint64_t m) { return (m >> s) & 1; }));
        if (hits > most) {
          most = hits;
          pick = s;
        }
      }
      best |= std::uint64_t{1} << pick;
      std::erase_if(left, [&](std::uint64_t m) { return (m >> pick) & 1; });
    }
  }
  std::vector<std::string> out;
  for (std::size_t s = 0; s < n && s < 64; ++s)
    if ((best >> s) & 1) out.push_back(setups[s]);
  return out;
}

Result<json> sweep_task(const spec::Task& task, const std::vector<runner::Sample>& samples,
                        const BenchOptions& options, const std::string& cache_dir, std::ostream& out) {
  int point_number = 0;
  auto make = [&](std::string axis, std::string value) {
    Point p{std::move(axis), std::move(value), task, {}, {}};
    // Each point renders everything itself: an empty cache of its own.
    p.options.cache_dir =
        (fs::path(cache_dir) / ("sweep-" + task.name + "-" + std::to_string(point_number++))).string();
    return p;
  };
  auto wants = [&](const char* axis) {
    return std::find(options.sweep.begin(), options.sweep.end(), axis) != options.sweep.end();
  };
  json result = {{"task", task.name}, {"resolution", task.resolution}, {"points", json::array()}};
  char line[768];
  out << "\nspeed against error, task " << task.name
      << " (each point: a fresh process, an empty render cache, `verify`, then every sample and library "
         "mistake timed)\n";
  std::snprintf(line, sizeof line, "  %-11s %-22s %9s %8s %8s %12s %7s %9s %s\n", "axis", "value", "ms/sub",
                "missed", "correct", "worst excess", "oracle", "weakest", "loses nothing");
  out << line;
  std::snprintf(line, sizeof line, "  %-11s %-22s %9s %8s %8s %12s %7s %9s\n", "", "", "", "mistakes",
                "failed", "(correct)", "bad", "mistake");
  out << line;
  auto record = [&](const Point& p, const json& r) {
    json row = r;
    row["axis"] = p.axis;
    row["value"] = p.value;
    row.erase("detected_by");
    const bool lossless = r["mistakes_missed"] == 0 && r["correct_failed"] == 0 &&
                          r["other_mismatches"] == 0 && r["oracle_failed"] == 0;
    row["loses_nothing"] = lossless;
    std::snprintf(line, sizeof line, "  %-11s %-22s %9.1f %4d/%-3d %4d/%-3d %12.4f %7d %8.1f%% %s\n",
                  p.axis.c_str(), p.value.c_str(), r["ms_per_submission"].get<double>(),
                  r["mistakes_missed"].get<int>(), r["mistakes"].get<int>(), r["correct_failed"].get<int>(),
                  r["correct"].get<int>(), r["worst_excess_correct"].get<double>(),
                  r["oracle_failed"].get<int>(), r["weakest_detection"].get<double>() * 100,
                  lossless ? "yes" : "no");
    out << line << std::flush;
    result["points"].push_back(row);
  };

  Point base = make("default", std::to_string(task.resolution) + " px, egl, all");
  auto base_result = evaluate(base, samples);
  if (!base_result) return std::unexpected(base_result.error());
  record(base, *base_result);

  if (wants("resolution")) {
    std::vector<int> sizes = options.resolutions;
    if (sizes.empty()) sizes = options.quick ? std::vector<int>{32} : std::vector<int>{32, 64, 256};
    for (int size : sizes) {
      if (size == task.resolution) continue;
      Point p = make("resolution", std::to_string(size) + " px");
      p.options.resolution = size;
      auto r = evaluate(p, samples);
      if (!r) return std::unexpected(r.error());
      record(p, *r);
    }
  }
  if (wants("scenes")) {
    std::vector<std::vector<std::string>> detected_by;
    for (const json& by : (*base_result)["detected_by"])
      detected_by.push_back(by.get<std::vector<std::string>>());
    const std::vector<std::string> all = (*base_result)["setups"].get<std::vector<std::string>>();
    const std::vector<std::string> smallest = smallest_detecting_set(all, detected_by);
    std::vector<std::string> dropped;
    for (const std::string& s : all)
      if (std::find(smallest.begin(), smallest.end(), s) == smallest.end()) dropped.push_back(s);
    result["smallest_detecting_set"] = smallest;
    result["dropped_by_smallest_set"] = dropped;
    if (smallest.size() < all.size() && !smallest.empty()) {
      Point p =
          make("scenes", "smallest " + std::to_string(smallest.size()) + " of " + std::to_string(all.size()));
      p.task = restricted(task, smallest);
      auto r = evaluate(p, samples);
      if (!r) return std::unexpected(r.error());
      record(p, *r);
    }
    std::string kept;
    for (const std::string& s : smallest) kept += (kept.empty() ? "" : ", ") + s;
    std::string left_out;
    for (const std::string& s : dropped) left_out += (left_out.empty() ? "" : ", ") + s;
    out << "  smallest set that detects every library mistake: " << kept << "\n  (it leaves out " << left_out
        << ")\n";
  }
  if (wants("backend")) {
    for (const std::string& backend : options.backends) {
      if (backend == "egl") continue;
      Point p = make("backend", backend);
      if (backend == "softpipe")
        p.environment.push_back({"GALLIUM_DRIVER", "softpipe"});
      else
        p.options.backend = *engine::parse_backend(backend);
      auto r = evaluate(p, samples);
      // Newer Mesa has no OSMesa (docs/platform.md section 2): where it is not installed, the
      // sweep says so and goes on.
      if (!r && backend == "osmesa" && engine::says_not_installed(r.error().message)) {
        out << "  backend osmesa: skipped, libOSMesa is not installed here\n";
        continue;
      }
      if (!r) return std::unexpected(r.error());
      record(p, *r);
    }
  }
  if (wants("threads")) {
    std::vector<int> counts = options.threads;
    if (counts.empty()) counts = options.quick ? std::vector<int>{1} : std::vector<int>{1, 2};
    for (int n : counts) {
      Point p = make("threads", "LP_NUM_THREADS=" + std::to_string(n));
      p.environment.push_back({"LP_NUM_THREADS", std::to_string(n)});
      auto r = evaluate(p, samples);
      if (!r) return std::unexpected(r.error());
      record(p, *r);
    }
  }
  // The fastest point that loses nothing.
  const json* fastest = nullptr;
  for (const json& p : result["points"])
    if (p["loses_nothing"].get<bool>() &&
        (!fastest || p["ms_per_submission"].get<double>() < (*fastest)["ms_per_submission"].get<double>()))
      fastest = &p;
  if (fastest) {
    result["fastest_lossless"] = {{"axis", (*fastest)["axis"]},
                                  {"value", (*fastest)["value"]},
                                  {"ms_per_submission", (*fastest)["ms_per_submission"]}};
    out << "  fastest point that loses nothing: " << (*fastest)["axis"].get<std::string>() << " "
        << (*fastest)["value"].get<std::string>() << ", "
        << static_cast<int>((*fastest)["ms_per_submission"].get<double>()) << " ms per submission\n";
  } else {
    out << "  no point loses nothing\n";
  }
  return result;
}

}  // namespace grader::bench
