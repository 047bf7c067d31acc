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

// The samples' part of a point's figures: the correct formulations failed, the mistakes missed
// and the other mismatches, by name, and the worst excess of a correct one.
struct SampleFigures {
  int missed = 0, correct_failed = 0, other = 0;
  float worst_excess = 0;
  double worst_fraction = 0;
  json missed_names = json::array(), failed_names = json::array();
};

SampleFigures sample_figures(const runner::TaskVerification& verified) {
  SampleFigures f;
  for (const runner::VerifyRow& row : verified.rows) {
    const bool correct = row.sample.verdict == Verdict::pass;
    if (correct) {
      f.worst_excess = std::max(f.worst_excess, row.worst_excess);
      f.worst_fraction = std::max(f.worst_fraction, row.worst_fail_fraction);
    }
    if (row.outcome.matches) continue;
    if (correct) {
      ++f.correct_failed;
      f.failed_names.push_back(row.sample.name);
    } else if (row.sample.verdict == Verdict::fail) {
      ++f.missed;
      f.missed_names.push_back(row.sample.name);
    } else {
      ++f.other;
    }
  }
  return f;
}

// What verifying a point found: its figures but for the time per submission. The library
// mistakes missed count with the samples'; each mistake's detecting setups, for the smallest set.
json verification_figures(const runner::TaskVerification& verified) {
  SampleFigures f = sample_figures(verified);
  json detected_by = json::array();
  double weakest = 1.0;
  std::string weakest_code;
  for (const runner::MistakeRow& row : verified.mistakes) {
    if (row.ok() && row.weakest_fail_fraction < weakest) {
      weakest = row.weakest_fail_fraction;
      weakest_code = row.mistake.code;
    }
    if (!row.ok()) {
      ++f.missed;
      f.missed_names.push_back(row.mistake.code);
    }
    json by = json::array();
    if (row.ok())
      for (const spec::SetupName& setup : row.detected_by) by.push_back(spec::setup_label(setup));
    detected_by.push_back(std::move(by));
  }
  if (weakest_code.empty()) weakest = 0;
  int oracle_bad = 0;
  for (const runner::OracleRow& row : verified.oracle)
    if (!row.ok) ++oracle_bad;
  json setups = json::array();
  for (const spec::SetupName& setup : verified.setups) setups.push_back(spec::setup_label(setup));
  const auto is = [](Verdict verdict) {
    return [verdict](const runner::VerifyRow& r) { return r.sample.verdict == verdict; };
  };
  return json{{"mistakes", verified.mistakes.size() +
                               static_cast<std::size_t>(std::count_if(
                                   verified.rows.begin(), verified.rows.end(), is(Verdict::fail)))},
              {"mistakes_missed", f.missed},
              {"missed", f.missed_names},
              {"correct", std::count_if(verified.rows.begin(), verified.rows.end(), is(Verdict::pass))},
              {"correct_failed", f.correct_failed},
              {"failed", f.failed_names},
              {"other_mismatches", f.other},
              {"worst_excess_correct", f.worst_excess},
              {"worst_fail_fraction_correct", f.worst_fraction},
              {"oracle_failed", oracle_bad},
              {"weakest_detection", weakest},
              {"weakest_mistake", weakest_code},
              {"oracle_rows", verified.oracle.size()},
              {"setups", setups},
              {"detected_by", detected_by},
              {"renderer", verified.renderer}};
}

// Times a check of every sample of the point's task and of every library mistake, the render
// cache warm from verifying: the time per submission, added to `figures`.
Result<void> time_submissions(const Point& point, const std::vector<runner::Sample>& samples, json& figures) {
  auto session = runner::Session::open(point.task, point.options);
  if (!session) return std::unexpected(session.error());
  (*session)->check(Submission{point.task.reference_dir, "", ""});
  double total = 0;
  std::size_t count = 0;
  std::vector<std::string> folders;
  for (const runner::Sample& s : samples)
    if (s.task == point.task.name) folders.push_back(s.folder);
  // A family's folder does not compile alone (its macro is the grader's to define): those are
  // timed by verify's own rows.
  for (const spec::Mistake& m : point.task.mistakes)
    if (!m.parameter) folders.push_back(m.folder);
  for (const std::string& folder : folders) {
    const auto start = std::chrono::steady_clock::now();
    (*session)->check(Submission{folder, "", ""});
    total += seconds_since(start);
    ++count;
  }
  figures["ms_per_submission"] = count ? total * 1000 / static_cast<double>(count) : 0.0;
  figures["timed_submissions"] = count;
  return {};
}

// Verifies the task at one point, then times a check of every sample (the cache now warm).
Result<json> evaluate(const Point& point, const std::vector<runner::Sample>& samples) {
  return in_child(
      [&]() -> Result<json> {
        auto verified = runner::verify_task(point.task, samples, point.options, {});
        if (!verified) return std::unexpected(verified.error());
        json figures = verification_figures(*verified);
        if (Result<void> timed = time_submissions(point, samples, figures); !timed)
          return std::unexpected(timed.error());
        return figures;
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

namespace {

// One task's sweep: its points, each evaluated in a process of its own with a render cache of its
// own, and a row of the table printed as each comes.
struct Sweep {
  const spec::Task& task;
  const std::vector<runner::Sample>& samples;
  const BenchOptions& options;
  const std::string& cache_dir;
  std::ostream& out;
  json result = {{"task", task.name}, {"resolution", task.resolution}, {"points", json::array()}};
  int point_number = 0;

  // A point of `axis` at `value`: the task's own settings until the caller changes them.
  Point make(std::string axis, std::string value) {
    Point p{std::move(axis), std::move(value), task, {}, {}};
    // Each point renders everything itself: an empty cache of its own.
    p.options.cache_dir =
        (fs::path(cache_dir) / ("sweep-" + task.name + "-" + std::to_string(point_number++))).string();
    return p;
  }

  bool wants(const char* axis) const {
    return std::find(options.sweep.begin(), options.sweep.end(), axis) != options.sweep.end();
  }

  void print_header() {
    out << "\nspeed against error, task " << task.name
        << " (each point: a fresh process, an empty render cache, `verify`, then every sample and library "
           "mistake timed)\n";
    char line[768];
    std::snprintf(line, sizeof line, "  %-11s %-22s %9s %8s %8s %12s %7s %9s %s\n", "axis", "value", "ms/sub",
                  "missed", "correct", "worst excess", "oracle", "weakest", "loses nothing");
    out << line;
    std::snprintf(line, sizeof line, "  %-11s %-22s %9s %8s %8s %12s %7s %9s\n", "", "", "", "mistakes",
                  "failed", "(correct)", "bad", "mistake");
    out << line;
  }

  // Evaluates a point and, when it could be, records its row: in `result` and in the table.
  Result<json> evaluate_point(const Point& p) {
    auto r = evaluate(p, samples);
    if (r) record(p, *r);
    return r;
  }

  void record(const Point& p, const json& r) {
    json row = r;
    row["axis"] = p.axis;
    row["value"] = p.value;
    row.erase("detected_by");
    const bool lossless = r["mistakes_missed"] == 0 && r["correct_failed"] == 0 &&
                          r["other_mismatches"] == 0 && r["oracle_failed"] == 0;
    row["loses_nothing"] = lossless;
    char line[768];
    std::snprintf(line, sizeof line, "  %-11s %-22s %9.1f %4d/%-3d %4d/%-3d %12.4f %7d %8.1f%% %s\n",
                  p.axis.c_str(), p.value.c_str(), r["ms_per_submission"].get<double>(),
                  r["mistakes_missed"].get<int>(), r["mistakes"].get<int>(), r["correct_failed"].get<int>(),
                  r["correct"].get<int>(), r["worst_excess_correct"].get<double>(),
                  r["oracle_failed"].get<int>(), r["weakest_detection"].get<double>() * 100,
                  lossless ? "yes" : "no");
    out << line << std::flush;
    result["points"].push_back(row);
  }
};

// The resolution axis: --resolutions, or 32, 64 and 256 px (--quick: 32), but the task's own.
Result<void> sweep_resolutions(Sweep& sweep) {
  std::vector<int> sizes = sweep.options.resolutions;
  if (sizes.empty()) sizes = sweep.options.quick ? std::vector<int>{32} : std::vector<int>{32, 64, 256};
  for (int size : sizes) {
    if (size == sweep.task.resolution) continue;
    Point p = sweep.make("resolution", std::to_string(size) + " px");
    p.options.resolution = size;
    if (auto r = sweep.evaluate_point(p); !r) return std::unexpected(r.error());
  }
  return {};
}

// The scenes axis: the smallest set of setups that detects every library mistake the default
// point detects (`base`), evaluated alone where it is smaller than all of them.
Result<void> sweep_scenes(Sweep& sweep, const json& base) {
  std::vector<std::vector<std::string>> detected_by;
  for (const json& by : base["detected_by"]) detected_by.push_back(by.get<std::vector<std::string>>());
  const std::vector<std::string> all = base["setups"].get<std::vector<std::string>>();
  const std::vector<std::string> smallest = smallest_detecting_set(all, detected_by);
  std::vector<std::string> dropped;
  for (const std::string& s : all)
    if (std::find(smallest.begin(), smallest.end(), s) == smallest.end()) dropped.push_back(s);
  sweep.result["smallest_detecting_set"] = smallest;
  sweep.result["dropped_by_smallest_set"] = dropped;
  if (smallest.size() < all.size() && !smallest.empty()) {
    Point p = sweep.make("scenes",
                         "smallest " + std::to_string(smallest.size()) + " of " + std::to_string(all.size()));
    p.task = restricted(sweep.task, smallest);
    if (auto r = sweep.evaluate_point(p); !r) return std::unexpected(r.error());
  }
  std::string kept;
  for (const std::string& s : smallest) kept += (kept.empty() ? "" : ", ") + s;
  std::string left_out;
  for (const std::string& s : dropped) left_out += (left_out.empty() ? "" : ", ") + s;
  sweep.out << "  smallest set that detects every library mistake: " << kept << "\n  (it leaves out "
            << left_out << ")\n";
  return {};
}

// The backend axis: every backend of --backends but EGL, the default point's.
Result<void> sweep_backends(Sweep& sweep) {
  for (const std::string& backend : sweep.options.backends) {
    if (backend == "egl") continue;
    Point p = sweep.make("backend", backend);
    if (backend == "softpipe")
      p.environment.push_back({"GALLIUM_DRIVER", "softpipe"});
    else
      p.options.backend = *engine::parse_backend(backend);
    auto r = sweep.evaluate_point(p);
    // Newer Mesa has no OSMesa (docs/platform.md section 2): where it is not installed, the
    // sweep says so and goes on.
    if (!r && backend == "osmesa" && engine::says_not_installed(r.error().message)) {
      sweep.out << "  backend osmesa: skipped, libOSMesa is not installed here\n";
      continue;
    }
    if (!r) return std::unexpected(r.error());
  }
  return {};
}

// The threads axis: llvmpipe's LP_NUM_THREADS, --threads or 1 and 2 (--quick: 1).
Result<void> sweep_threads(Sweep& sweep) {
  std::vector<int> counts = sweep.options.threads;
  if (counts.empty()) counts = sweep.options.quick ? std::vector<int>{1} : std::vector<int>{1, 2};
  for (int n : counts) {
    Point p = sweep.make("threads", "LP_NUM_THREADS=" + std::to_string(n));
    p.environment.push_back({"LP_NUM_THREADS", std::to_string(n)});
    if (auto r = sweep.evaluate_point(p); !r) return std::unexpected(r.error());
  }
  return {};
}

// The fastest point that loses nothing, in the result and in words.
void report_fastest(Sweep& sweep) {
  const json* fastest = nullptr;
  for (const json& p : sweep.result["points"])
    if (p["loses_nothing"].get<bool>() &&
        (!fastest || p["ms_per_submission"].get<double>() < (*fastest)["ms_per_submission"].get<double>()))
      fastest = &p;
  if (fastest) {
    sweep.result["fastest_lossless"] = {{"axis", (*fastest)["axis"]},
                                        {"value", (*fastest)["value"]},
                                        {"ms_per_submission", (*fastest)["ms_per_submission"]}};
    sweep.out << "  fastest point that loses nothing: " << (*fastest)["axis"].get<std::string>() << " "
              << (*fastest)["value"].get<std::string>() << ", "
              << static_cast<int>((*fastest)["ms_per_submission"].get<double>()) << " ms per submission\n";
  } else {
    sweep.out << "  no point loses nothing\n";
  }
}

}  // namespace

Result<json> sweep_task(const spec::Task& task, const std::vector<runner::Sample>& samples,
                        const BenchOptions& options, const std::string& cache_dir, std::ostream& out) {
  Sweep sweep{task, samples, options, cache_dir, out};
  sweep.print_header();
  Point base = sweep.make("default", std::to_string(task.resolution) + " px, egl, all");
  auto base_result = sweep.evaluate_point(base);
  if (!base_result) return std::unexpected(base_result.error());
  if (sweep.wants("resolution"))
    if (Result<void> swept = sweep_resolutions(sweep); !swept) return std::unexpected(swept.error());
  if (sweep.wants("scenes"))
    if (Result<void> swept = sweep_scenes(sweep, *base_result); !swept) return std::unexpected(swept.error());
  if (sweep.wants("backend"))
    if (Result<void> swept = sweep_backends(sweep); !swept) return std::unexpected(swept.error());
  if (sweep.wants("threads"))
    if (Result<void> swept = sweep_threads(sweep); !swept) return std::unexpected(swept.error());
  report_fastest(sweep);
  return std::move(sweep.result);
}

}  // namespace grader::bench
