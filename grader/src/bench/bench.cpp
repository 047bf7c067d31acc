// `grader bench` (bench.h): stage times, check latency, bulk throughput, the bare-minimum and
// naive baselines, mutate's timing. Long because it is one command of many measurements, each a
// function of its own (sweep.cpp has the sweeps).
#include "bench/bench.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string_view>
#include <system_error>

#include "bench/child.h"
#include "bench/plots.h"
#include "bench/sweep.h"
#include "checks/samples.h"
#include "classroom/bulk.h"
#include "classroom/worker_pool.h"
#include "core/heap.h"
#include "core/stage_times.h"
#include "engine/engine.h"
#include "plan/plan.h"
#include "report/json.h"
#include "report/text.h"
#include "scene/mesh.h"
#include "session/session.h"
#include "session/submission_files.h"

namespace grader::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// The stages in the order of a check, with the words the table shows.
struct StageName {
  const char* key;
  const char* label;
  double StageTimes::*field;
};
const StageName kStages[] = {
    {"context", "context (EGL, engine)", &StageTimes::context},
    {"setup", "reference (glslang), meshes", &StageTimes::setup},
    {"frontend", "front end (glslang)", &StageTimes::frontend},
    {"compile", "GL compile + link", &StageTimes::compile},
    {"first_draw", "first draw (llvmpipe JIT)", &StageTimes::first_draw},
    {"draws", "draws", &StageTimes::draws},
    {"readback", "readback", &StageTimes::readback},
    {"cache", "render cache (disk)", &StageTimes::cache},
    {"compare", "comparison", &StageTimes::compare},
    {"diagnose", "diagnosis (mistake match)", &StageTimes::diagnose},
    {"report", "report (JSON, summary)", &StageTimes::report},
};

// Milliseconds per stage, divided by `count`; "other" is what no stage accounts for.
json stage_json(const StageTimes& t, double total_seconds, double count) {
  json j;
  double sum = 0;
  for (const StageName& s : kStages) {
    j[s.key] = t.*(s.field) * 1000 / count;
    sum += t.*(s.field);
  }
  // Judging on its own thread while the draws go on: beside the check's time, not in it.
  j["compare_beside"] = t.compare_beside * 1000 / count;
  j["other"] = std::max(0.0, total_seconds - sum) * 1000 / count;
  j["total"] = total_seconds * 1000 / count;
  j["renders"] = static_cast<double>(t.renders + t.first_renders) / count;
  return j;
}

// The report stage, as `check` and `grade` do it: the JSON text and the summary.
void time_report(const Report& report) {
  StageTimer timer(&StageTimes::report);
  const std::string json_text = report::to_json(report).dump(2);
  const std::string summary = report::summary(report, false);
  if (json_text.empty() || summary.empty()) std::abort();
}

std::vector<runner::Sample> corpus_of(const spec::Task& task, const std::vector<runner::Sample>& all,
                                      bool quick) {
  std::vector<runner::Sample> corpus;
  for (const runner::Sample& s : all)
    if (s.task == task.name) corpus.push_back(s);
  if (corpus.empty())
    corpus.push_back({task.name, "reference", task.reference_dir, "", Verdict::pass, {}, {}});
  if (quick && corpus.size() > 6) {
    // Evenly spread, so compile errors, passes and mistakes all stay.
    std::vector<runner::Sample> few;
    for (std::size_t i = 0; i < 6; ++i) few.push_back(corpus[i * corpus.size() / 6]);
    corpus = few;
  }
  return corpus;
}

std::string temp_dir(const std::string& what) {
  std::string pattern = (fs::temp_directory_path() / ("grader-bench-" + what + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) return "";
  return pattern;
}

struct TaskContext {
  const spec::Task& task;
  const std::vector<runner::Sample>& corpus;
  const BenchOptions& options;
  std::string cache_dir;
  std::string scratch;
};

CheckOptions check_options(const TaskContext& c) {
  CheckOptions o;
  o.cache_dir = c.cache_dir;
  return o;
}

// A fresh process, an empty render cache: open a session and check the reference solution.
Result<json> cold_check(const TaskContext& c) {
  return in_child([&]() -> Result<json> {
    StageTimes times;
    set_active_stage_times(&times);
    const auto start = Clock::now();
    auto session = runner::Session::open(c.task, check_options(c));
    if (!session) return std::unexpected(session.error());
    const Report report = (*session)->check(Submission{c.task.reference_dir, "", ""});
    time_report(report);
    const double total = seconds_since(start);
    set_active_stage_times(nullptr);
    return json{{"stages", stage_json(times, total, 1)},   {"renders", report.renders},
                {"verdict", verdict_name(report.verdict)}, {"renderer", (*session)->renderer()},
                {"setups", (*session)->setups().size()},   {"resolution", (*session)->resolution()}};
  });
}

// A fresh process, the render cache warm: open a session and check the reference (the latency
// of one check, from inside); then the corpus once to warm every cache, and again, timed: the
// steady cost of one submission in a worker.
Result<json> warm_and_steady(const TaskContext& c, const Environment& environment = {},
                             bool corpus_unseen = false) {
  return in_child(
      [&]() -> Result<json> {
        StageTimes warm;
        set_active_stage_times(&warm);
        const auto start = Clock::now();
        auto session = runner::Session::open(c.task, check_options(c));
        if (!session) return std::unexpected(session.error());
        const double rss_open = peak_rss_mb();
        const Report first = (*session)->check(Submission{c.task.reference_dir, "", ""});
        time_report(first);
        const double rss_first = peak_rss_mb();
        const double warm_total = seconds_since(start);
        set_active_stage_times(nullptr);
        // Warm every cache with the corpus first, unless each program must be new to the session.
        if (!corpus_unseen)
          for (const runner::Sample& s : c.corpus) (*session)->check(Submission{s.folder, "", ""});
        StageTimes steady;
        set_active_stage_times(&steady);
        json samples = json::array();
        double steady_total = 0;
        for (const runner::Sample& s : c.corpus) {
          const auto t0 = Clock::now();
          const Report report = (*session)->check(Submission{s.folder, "", ""});
          time_report(report);
          const double seconds = seconds_since(t0);
          steady_total += seconds;
          samples.push_back({{"name", s.name}, {"seconds", seconds}, {"renders", report.renders}});
        }
        set_active_stage_times(nullptr);
        return json{{"warm", stage_json(warm, warm_total, 1)},
                    {"steady", stage_json(steady, steady_total, static_cast<double>(c.corpus.size()))},
                    {"steady_seconds", steady_total},
                    {"samples", samples},
                    {"peak_rss_mb", peak_rss_mb()},
                    {"peak_rss_mb_after_open", rss_open},
                    {"peak_rss_mb_after_first_check", rss_first}};
      },
      environment);
}

// The bare minimum: one context, the programs, exactly the draws grading needs, read back;
// no front end, comparison, diagnosis or report.
Result<json> bare_minimum(const TaskContext& c, const Environment& environment = {}) {
  return in_child([&]() -> Result<json> {
    tune_heap();  // as the session does (core/heap.h)
    const spec::Task& task = c.task;
    const auto start = Clock::now();
    auto engine = engine::Engine::create(engine::Backend::egl);
    if (!engine) return std::unexpected(engine.error());
    auto read = [&](const std::string& folder, std::string(&sources)[2]) {
      const std::string names[2] = {task.vertex_file, task.fragment_file};
      for (int i = 0; i < 2; ++i) {
        auto text = runner::read_shader_file((fs::path(folder) / names[i]).string(), names[i], "", folder);
        if (!text) return false;
        sources[i] = *text;
      }
      return true;
    };
    const int size = task.resolution;
    const std::vector<plan::Setup> setups = plan::setups(task, size, size);
    const std::vector<plan::Pass> passes = plan::standard_passes(task);
    std::map<std::size_t, int> meshes;
    for (const plan::Setup& s : setups) {
      if (meshes.contains(s.scene)) continue;
      Result<scene::Mesh> mesh = scene::build_mesh(task.scenes[s.scene].mesh);
      // The mesh's place in the words: the task's line (bench::run) keeps only a problem's words.
      if (!mesh) return fail(format_problem(mesh.error()));
      meshes[s.scene] = (*engine)->upload_mesh(*mesh);
    }
    std::size_t draws = 0;
    auto draw_all = [&](int program) {
      for (const plan::Setup& s : setups)
        for (const plan::Pass& p : passes) {
          const Image image =
              (*engine)->render(program, meshes[s.scene], plan::pass_uniforms(task, s, p), s.width, s.height);
          if (image.width != s.width) std::abort();
          ++draws;
        }
    };
    std::string reference[2];
    if (!read(task.reference_dir, reference)) return fail(std::string("cannot read the reference"));
    const engine::ProgramBuild ref =
        (*engine)->build_program(runner::program_source(task, reference[0], reference[1]));
    draw_all(ref.id);
    // The reference as a submission: the single check of the bare minimum.
    const engine::ProgramBuild again =
        (*engine)->build_program(runner::program_source(task, reference[0], reference[1]));
    draw_all(again.id);
    (*engine)->release_program(again.id);
    const double single = seconds_since(start);
    const std::size_t single_draws = draws;
    draws = 0;
    json samples = json::array();
    double total = 0;
    for (const runner::Sample& s : c.corpus) {
      const auto t0 = Clock::now();
      std::string sources[2];
      if (read(s.folder, sources)) {
        const engine::ProgramBuild build =
            (*engine)->build_program(runner::program_source(task, sources[0], sources[1]));
        if (build.linked) {
          draw_all(build.id);
          (*engine)->release_program(build.id);
        }
      }
      const double seconds = seconds_since(t0);
      total += seconds;
      samples.push_back({{"name", s.name}, {"seconds", seconds}});
    }
    return json{{"single_check_ms", single * 1000},
                {"single_check_draws", single_draws},
                {"per_submission_ms", total * 1000 / static_cast<double>(c.corpus.size())},
                {"draws_per_submission", static_cast<double>(draws) / static_cast<double>(c.corpus.size())},
                {"samples", samples},
                {"peak_rss_mb", peak_rss_mb()}};
  }, environment);
}

// The corpus repeated into `root` until it holds at least `target` submissions, "<copy>-<name>".
// `distinct`: each copy's shader files end in a comment of their own, so that no two programs
// are the same text (no shader cache, ours or Mesa's, serves one from another), as in a class.
// `exact`: exactly `target` of them (the last copy cut short).
std::vector<runner::Sample> class_of(const TaskContext& c, int target, const fs::path& root, bool distinct,
                                     bool exact = false) {
  std::error_code ec;
  fs::remove_all(root, ec);
  fs::create_directories(root, ec);
  std::vector<runner::Sample> out;
  for (int copy = 0; out.size() < static_cast<std::size_t>(target); ++copy)
    for (const runner::Sample& s : c.corpus) {
      if (exact && out.size() >= static_cast<std::size_t>(target)) break;
      char prefix[16];
      std::snprintf(prefix, sizeof prefix, "%03d-", copy);
      runner::Sample student = s;
      student.name = prefix + s.name;
      student.folder = (root / student.name).string();
      fs::copy(s.folder, student.folder, fs::copy_options::recursive | fs::copy_options::copy_symlinks, ec);
      if (distinct)
        for (const auto& entry : fs::recursive_directory_iterator(student.folder, ec))
          if (entry.is_regular_file() && entry.path().extension() == ".glsl")
            std::ofstream(entry.path(), std::ios::app) << "\n// student " << student.name << "\n";
      out.push_back(std::move(student));
    }
  return out;
}

// `grade` over the class in `root` (`students` of them, class_of), timed from outside; the peak
// resident memory of the largest worker.
Result<json> grade_timed(const TaskContext& c, const fs::path& root, std::size_t students,
                         const Environment& environment, const std::string& label,
                         const std::vector<std::string>& flags) {
  std::error_code ec;
  const fs::path out = fs::path(c.scratch) / ("results-" + label);
  fs::remove_all(out, ec);
  const int workers = c.options.workers > 0 ? c.options.workers : runner::WorkerPool::cores();
  // As a person runs it: `grader grade` in its own process, timed from outside.
  std::vector<std::string> argv = {c.options.grader_binary,
                                   "grade",
                                   c.task.spec_path,
                                   root.string(),
                                   "--out",
                                   out.string(),
                                   "--cache",
                                   c.cache_dir,
                                   "--workers",
                                   std::to_string(workers)};
  argv.insert(argv.end(), flags.begin(), flags.end());
  const ProcessRun run = run_process(argv, environment);
  if (run.exit_code != 0) return fail("`grader grade` exited with status " + std::to_string(run.exit_code));
  const double n = static_cast<double>(students);
  return json{{"submissions", students},
              {"workers", workers},
              {"seconds", run.seconds},
              {"per_second", n / run.seconds},
              {"peak_rss_mb_per_worker", run.peak_rss_mb}};
}

// `grade` over the corpus repeated to at least `target` students (class_of), timed.
Result<json> bulk(const TaskContext& c, int target, const Environment& environment, const std::string& label,
                  const std::vector<std::string>& flags = {}, bool distinct = false) {
  const fs::path root = fs::path(c.scratch) / ("class-" + label);
  return grade_timed(c, root, class_of(c, target, root, distinct).size(), environment, label, flags);
}

// The naive harness: every render in its own process (`grader bench-render`), nothing cached.
// `count` renders are timed; a naive check needs as many as an uncached check draws.
json naive(const TaskContext& c, int count, const std::string& submission_folder) {
  const std::vector<plan::Setup> setups = plan::setups(c.task, c.task.resolution, c.task.resolution);
  const std::vector<plan::Pass> passes = plan::standard_passes(c.task);
  std::vector<double> times;
  int failures = 0;
  const std::string out = (fs::path(c.scratch) / "naive.bin").string();
  for (int i = 0; i < count; ++i) {
    const plan::Setup& setup = setups[static_cast<std::size_t>(i) % setups.size()];
    const plan::Pass& pass = passes[static_cast<std::size_t>(i / 2) % passes.size()];
    const std::string& folder = i % 2 == 0 ? c.task.reference_dir : submission_folder;
    const ProcessRun run = run_process({c.options.grader_binary, "bench-render", c.task.spec_path, folder,
                                        spec::setup_label(setup.name), pass.name, "--resolution",
                                        std::to_string(c.task.resolution), "--out", out});
    if (run.exit_code != 0) ++failures;
    times.push_back(run.seconds);
  }
  double mean = 0;
  for (double t : times) mean += t;
  mean /= static_cast<double>(std::max<std::size_t>(1, times.size()));
  return {{"renders_timed", times.size()},
          {"failures", failures},
          {"per_render_ms", mean * 1000},
          {"median_render_ms", median(times) * 1000}};
}

json latency(const TaskContext& c, int runs, bool cached) {
  std::vector<double> times;
  int bad = 0;
  for (int i = 0; i < runs; ++i) {
    std::vector<std::string> argv = {c.options.grader_binary, "check", c.task.spec_path, c.task.reference_dir,
                                     "--quiet"};
    if (cached) {
      argv.push_back("--cache");
      argv.push_back(c.cache_dir);
    } else {
      argv.push_back("--no-cache");
    }
    const ProcessRun run = run_process(argv);
    if (run.exit_code != 0) ++bad;
    times.push_back(run.seconds * 1000);
  }
  return {{"runs", runs},
          {"median_ms", median(times)},
          {"min_ms", *std::min_element(times.begin(), times.end())},
          {"max_ms", *std::max_element(times.begin(), times.end())},
          {"not_pass", bad}};
}

void print_stages(std::ostream& out, const json& cold, const json& warm, const json& steady,
                  const json& fresh, std::size_t n) {
  char line[256];
  std::snprintf(line, sizeof line, "  %-28s %12s %12s %16s %16s\n", "stage (ms)", "check, cold",
                "check, warm", "per submission", "per submission,");
  out << line;
  std::snprintf(line, sizeof line, "  %-28s %12s %12s %16s %16s\n", "", "cache", "cache",
                ("(steady, n=" + std::to_string(n) + ")").c_str(), "Mesa cache off");
  out << line;
  auto cell = [&](const json& column, const char* key, const char* format) {
    char text[32] = "-";
    if (column.is_object()) std::snprintf(text, sizeof text, format, column[key].get<double>());
    return std::string(text);
  };
  auto row = [&](const char* key, const char* label, const char* format) {
    std::snprintf(line, sizeof line, "  %-28s %12s %12s %16s %16s\n", label, cell(cold, key, format).c_str(),
                  cell(warm, key, format).c_str(), cell(steady, key, format).c_str(),
                  cell(fresh, key, format).c_str());
    out << line;
  };
  for (const StageName& s : kStages) {
    row(s.key, s.label, "%.1f");
    if (s.field == &StageTimes::compare) row("compare_beside", "  beside the draws (thread)", "%.1f");
  }
  row("other", "other (unattributed)", "%.1f");
  row("total", "total", "%.1f");
  row("renders", "renders", "%.1f");
}

// What ours does beyond the bare minimum, per submission: the largest such stage.
std::string largest_overhead(const json& stages) {
  std::string best;
  double most = -1;
  for (const char* key : {"frontend", "cache", "compare", "diagnose", "report", "other"})
    if (stages[key].get<double>() > most) {
      most = stages[key].get<double>();
      best = key;
    }
  return best + " (" + std::to_string(static_cast<int>(most)) + " ms per submission)";
}

// Which stage of a stage table takes longest.
std::string largest_stage(const json& stages) {
  std::string best;
  double most = -1;
  for (const StageName& s : kStages)
    if (stages[s.key].get<double>() > most) {
      most = stages[s.key].get<double>();
      best = s.key;
    }
  return best + " (" + std::to_string(static_cast<int>(most)) + " ms)";
}

// What the phases of bench_task measure and hand on to the later ones.
struct TaskFigures {
  json cold;          // cold_check
  json warm;          // warm_and_steady
  json latency_warm;  // `grader check` with the cache warm
  json bulk;          // `grade` of the class, as it runs by default
};

// Where the time of one check goes, stage by stage: a check in a fresh process with an empty
// render cache, one with it warm, and the steady cost of a submission (with Mesa's shader cache
// off too, but for --quick).
Result<void> measure_stages(const TaskContext& c, TaskFigures& f, json& result, std::ostream& out) {
  auto cold = cold_check(c);
  if (!cold) return std::unexpected(cold.error());
  auto warm = warm_and_steady(c);
  if (!warm) return std::unexpected(warm.error());
  f.cold = *cold;
  f.warm = *warm;
  result["renderer"] = f.cold["renderer"];
  result["setups"] = f.cold["setups"];
  result["resolution"] = f.cold["resolution"];
  result["stages"] = {{"cold", f.cold["stages"]}, {"warm", f.warm["warm"]}, {"steady", f.warm["steady"]}};
  result["session_peak_rss_mb"] = {{"after_open", f.warm["peak_rss_mb_after_open"]},
                                   {"after_first_check", f.warm["peak_rss_mb_after_first_check"]},
                                   {"after_corpus", f.warm["peak_rss_mb"]}};
  out << "task " << c.task.name << ": " << f.cold["setups"].get<int>() << " setups, "
      << f.cold["resolution"].get<int>() << " px, " << c.corpus.size() << " samples; "
      << f.cold["renderer"].get<std::string>() << "\n";
  json fresh;  // every submission's program compiled afresh, as for distinct students
  if (!c.options.quick) {
    auto run_fresh = warm_and_steady(c, {{"MESA_SHADER_CACHE_DISABLE", "true"}});
    if (!run_fresh) return std::unexpected(run_fresh.error());
    fresh = (*run_fresh)["steady"];
    result["stages"]["steady_no_mesa_shader_cache"] = fresh;
  }
  print_stages(out, f.cold["stages"], f.warm["warm"], f.warm["steady"], fresh, c.corpus.size());
  return {};
}

// The latency of `grader check` as a student runs it, with the render cache warm and without.
void measure_latency(const TaskContext& c, TaskFigures& f, json& result, std::ostream& out) {
  const int runs = c.options.latency_runs > 0 ? c.options.latency_runs : (c.options.quick ? 1 : 5);
  f.latency_warm = latency(c, runs, true);
  const json latency_cold = latency(c, c.options.quick ? 1 : std::max(1, runs / 2 + 1), false);
  result["check_latency"] = {{"warm_cache", f.latency_warm}, {"no_cache", latency_cold}};
  char line[512];
  std::snprintf(
      line, sizeof line,
      "  grader check (fresh process, reference): cache warm median %.0f ms (min %.0f, max %.0f, n=%d); "
      "no cache median %.0f ms (n=%d)\n",
      f.latency_warm["median_ms"].get<double>(), f.latency_warm["min_ms"].get<double>(),
      f.latency_warm["max_ms"].get<double>(), runs, latency_cold["median_ms"].get<double>(),
      latency_cold["runs"].get<int>());
  out << line;
}

// Bulk throughput and peak memory per worker: `grade` of the class as it runs by default, and
// but for --quick with --no-html, and (phong) with Mesa's shader cache off.
Result<void> measure_bulk(const TaskContext& c, TaskFigures& f, json& result, std::ostream& out) {
  const BenchOptions& options = c.options;
  const int target = options.bulk_submissions > 0 ? options.bulk_submissions : (options.quick ? 6 : 200);
  auto bulk_run = bulk(c, target, {}, "default");
  if (!bulk_run) return std::unexpected(bulk_run.error());
  f.bulk = *bulk_run;
  result["bulk"] = f.bulk;
  auto print_bulk = [&](const char* what, const json& r) {
    char line[512];
    std::snprintf(
        line, sizeof line,
        "  %s: %d submissions in %.2f s with %d workers: %.1f submissions/s; peak RSS %.0f MB per worker\n",
        what, r["submissions"].get<int>(), r["seconds"].get<double>(), r["workers"].get<int>(),
        r["per_second"].get<double>(), r["peak_rss_mb_per_worker"].get<double>());
    out << line;
  };
  print_bulk("grade (report.html and its pictures)", f.bulk);
  if (!options.quick) {
    auto plain = bulk(c, target, {}, "no-html", {"--no-html"});
    if (!plain) return std::unexpected(plain.error());
    result["bulk_no_html"] = *plain;
    print_bulk("grade --no-html", *plain);
  }
  if (!options.quick && c.task.name == "phong") {
    // Every submission's program compiled afresh, as for a class of distinct students (the
    // repeated corpus would otherwise hit Mesa's own shader cache).
    auto distinct =
        bulk(c, target, {{"MESA_SHADER_CACHE_DISABLE", "true"}}, "no-mesa-cache", {"--no-html"}, true);
    if (!distinct) return std::unexpected(distinct.error());
    result["bulk_no_html_no_mesa_shader_cache"] = *distinct;
    print_bulk("grade --no-html, Mesa shader cache off", *distinct);
  }
  return {};
}

// The folder of the first sample (not the reference) that the warm run rendered for: the naive
// harness's submission. The reference where there is none.
std::string rendered_sample(const TaskContext& c, const json& warm) {
  std::string folder = c.task.reference_dir;
  for (const json& s : warm["samples"])
    if (s["renders"].get<int>() > 0 && s["name"] != "reference") {
      const std::string name = s["name"].get<std::string>();  // a string, not a json, to compare with
      for (const runner::Sample& sample : c.corpus)
        if (sample.name == name) folder = sample.folder;
      break;
    }
  return folder;
}

// Ours and the bare minimum per submission, in alternating rounds (each in a fresh child): the
// draws dominate both and drift from minute to minute on a shared machine, so the ratio is taken
// of the medians of rounds run side by side, not of one run of each. The first round is the
// one already run (`warm`, `bare`); the others run as it did (`environment`, `corpus_unseen`:
// warm_and_steady's).
Result<void> ratio_rounds(const TaskContext& c, const json& warm, const json& bare, std::vector<double>& ours,
                          std::vector<double>& bares, const Environment& environment = {},
                          bool corpus_unseen = false) {
  ours = {warm["steady"]["total"].get<double>()};
  bares = {bare["per_submission_ms"].get<double>()};
  for (int round = 1; round < (c.options.quick ? 1 : 3); ++round) {
    auto ours_again = warm_and_steady(c, environment, corpus_unseen);
    auto bare_again = bare_minimum(c, environment);
    if (!ours_again) return std::unexpected(ours_again.error());
    if (!bare_again) return std::unexpected(bare_again.error());
    ours.push_back((*ours_again)["steady"]["total"].get<double>());
    bares.push_back((*bare_again)["per_submission_ms"].get<double>());
  }
  return {};
}

// The two baselines beside ours: the bare minimum (bare_minimum) and the naive harness (naive),
// and the ratios of ours to them.
Result<void> measure_baselines(const TaskContext& c, const TaskFigures& f, json& result, std::ostream& out) {
  auto bare = bare_minimum(c);
  if (!bare) return std::unexpected(bare.error());
  result["bare"] = *bare;
  const int naive_count = c.options.naive_renders > 0 ? c.options.naive_renders : (c.options.quick ? 2 : 8);
  json naive_run = naive(c, naive_count, rendered_sample(c, f.warm));
  const double naive_renders = f.cold["renders"].get<double>();
  std::vector<double> ours_rounds, bare_rounds;
  if (Result<void> rounds = ratio_rounds(c, f.warm, *bare, ours_rounds, bare_rounds); !rounds) return rounds;
  result["ratio_rounds"] = {{"ours_per_submission_ms", ours_rounds}, {"bare_per_submission_ms", bare_rounds}};
  const double steady_ms = median(ours_rounds);
  const double bare_ms = median(bare_rounds);
  const double naive_check_ms =
      naive_renders * naive_run["per_render_ms"].get<double>() + f.warm["steady"]["compare"].get<double>();
  naive_run["renders_per_check"] = naive_renders;
  naive_run["per_check_ms"] = naive_check_ms;
  result["naive"] = naive_run;

  const double bulk_per_submission_ms =
      1000.0 * f.bulk["workers"].get<double>() / f.bulk["per_second"].get<double>();
  const double warm_in_process_ms = f.warm["warm"]["total"].get<double>();
  json ratios = {
      {"ours_over_bare_per_submission", steady_ms / bare_ms},
      {"ours_over_bare_single_check", warm_in_process_ms / (*bare)["single_check_ms"].get<double>()},
      {"naive_over_ours_check", naive_check_ms / f.latency_warm["median_ms"].get<double>()},
      {"naive_over_ours_bulk", naive_check_ms / bulk_per_submission_ms},
  };
  result["ratios"] = ratios;
  char line[512];
  std::snprintf(line, sizeof line,
                "  bare minimum: %.1f ms per submission (%.0f draws; median of %zu rounds alternating with "
                "ours), single check %.0f ms in-process; ours %.1f and %.0f ms: ours/bare %.2fx per "
                "submission, %.2fx single check\n",
                bare_ms, (*bare)["draws_per_submission"].get<double>(), bare_rounds.size(),
                (*bare)["single_check_ms"].get<double>(), steady_ms, warm_in_process_ms,
                ratios["ours_over_bare_per_submission"].get<double>(),
                ratios["ours_over_bare_single_check"].get<double>());
  out << line;
  std::snprintf(
      line, sizeof line,
      "  naive harness: %.0f ms per render in its own process (%d timed) x %.0f renders = %.1f s per "
      "check: naive/ours %.0fx against `grader check`, %.0fx against bulk\n",
      naive_run["per_render_ms"].get<double>(), naive_count, naive_renders, naive_check_ms / 1000,
      ratios["naive_over_ours_check"].get<double>(), ratios["naive_over_ours_bulk"].get<double>());
  out << line;
  return {};
}

// One task's figures, phase by phase: the stage table, check latency, bulk throughput, the
// baselines; then its slowest stages.
Result<json> bench_task(const spec::Task& task, const std::vector<runner::Sample>& all,
                        const BenchOptions& options, const std::string& cache_dir, const std::string& scratch,
                        std::ostream& out) {
  const std::vector<runner::Sample> corpus = corpus_of(task, all, options.quick);
  TaskContext c{task, corpus, options, cache_dir, scratch};
  json result;
  result["task"] = task.name;
  result["corpus"] = corpus.size();
  TaskFigures f;
  if (Result<void> stages = measure_stages(c, f, result, out); !stages)
    return std::unexpected(stages.error());
  measure_latency(c, f, result, out);
  if (Result<void> bulk_runs = measure_bulk(c, f, result, out); !bulk_runs)
    return std::unexpected(bulk_runs.error());
  if (Result<void> baselines = measure_baselines(c, f, result, out); !baselines)
    return std::unexpected(baselines.error());
  result["slowest_stage"] = {{"check_warm", largest_stage(f.warm["warm"])},
                             {"per_submission", largest_stage(f.warm["steady"])},
                             {"over_bare", largest_overhead(f.warm["steady"])}};
  out << "  largest stage: " << result["slowest_stage"]["check_warm"].get<std::string>()
      << " in a warm check, " << result["slowest_stage"]["per_submission"].get<std::string>()
      << " per submission\n"
      << std::flush;
  return result;
}

// The targets of issue 7, for phong (benchmark figures, not tests).
json targets(const json& r, std::ostream& out) {
  const double check_ms = r["check_latency"]["warm_cache"]["median_ms"].get<double>();
  const double per_second = r["bulk"]["per_second"].get<double>();
  const double bare = r["ratios"]["ours_over_bare_per_submission"].get<double>();
  const double naive = r["ratios"]["naive_over_ours_check"].get<double>();
  const double rss = r["bulk"]["peak_rss_mb_per_worker"].get<double>();
  json t = json::array();
  auto add = [&](const std::string& what, double value, const std::string& goal, bool met,
                 const std::string& note) {
    t.push_back({{"target", what}, {"value", value}, {"goal", goal}, {"met", met}});
    char line[512];
    std::snprintf(line, sizeof line, "  %-34s %10.2f  %-10s %s%s\n", what.c_str(), value, goal.c_str(),
                  met ? "met" : "MISSED", met || note.empty() ? "" : ("; held back by " + note).c_str());
    out << line;
  };
  out << "targets (" << r["task"].get<std::string>() << "):\n";
  add("check latency, ms (warm cache)", check_ms, "< 500", check_ms < 500,
      r["slowest_stage"]["check_warm"].get<std::string>());
  add("bulk, submissions/s", per_second, ">= 8", per_second >= 8,
      r["slowest_stage"]["per_submission"].get<std::string>());
  add("ours / bare minimum", bare, "<= 1.1", bare <= 1.1, r["slowest_stage"]["over_bare"].get<std::string>());
  if (r.contains("bulk_no_html")) {
    const double plain = r["bulk_no_html"]["per_second"].get<double>();
    add("bulk --no-html, submissions/s", plain, ">= 8", plain >= 8,
        r["slowest_stage"]["per_submission"].get<std::string>());
  }
  if (r.contains("bulk_no_html_no_mesa_shader_cache")) {
    const double distinct = r["bulk_no_html_no_mesa_shader_cache"]["per_second"].get<double>();
    add("bulk, Mesa shader cache off, /s", distinct, ">= 8", distinct >= 8,
        "first draw (llvmpipe JIT) of every submission's program");
  }
  add("naive / ours", naive, ">= 10", naive >= 10, "");
  add("peak RSS per worker, MB", rss, "< 300", rss < 300,
      "the pictures of report.html (OpenImageIO's module is loaded into every worker)");
  if (r.contains("bulk_no_html")) {
    const double plain = r["bulk_no_html"]["peak_rss_mb_per_worker"].get<double>();
    add("peak RSS per worker --no-html, MB", plain, "< 300", plain < 300, "the worker's session");
  }
  return t;
}

// A class of distinct students (--distinct): the corpus made into `target` different programs
// (class_of), Mesa's shader cache off, graded by `grade --no-html` from outside; and the stage
// table of a worker's session over the same programs, each new to it.
Result<json> distinct_class(const spec::Task& task, const std::vector<runner::Sample>& all,
                            const BenchOptions& options, const std::string& cache_dir,
                            const std::string& scratch, std::ostream& out) {
  const std::vector<runner::Sample> corpus = corpus_of(task, all, options.quick);
  const int target = options.bulk_submissions > 0 ? options.bulk_submissions : (options.quick ? 6 : 200);
  const Environment no_mesa_cache = {{"MESA_SHADER_CACHE_DISABLE", "true"}};
  TaskContext c{task, corpus, options, cache_dir, scratch};
  // One class serves both: `grade` leaves the folders as they were, and caches no student's
  // renders, so the session sees each program for the first time too.
  const fs::path root = fs::path(scratch) / "class-distinct";
  const std::vector<runner::Sample> students = class_of(c, target, root, true);
  auto graded = grade_timed(c, root, students.size(), no_mesa_cache, "distinct", {"--no-html"});
  if (!graded) return std::unexpected(graded.error());
  TaskContext each{task, students, options, cache_dir, scratch};
  auto stages = warm_and_steady(each, no_mesa_cache, true);
  if (!stages) return std::unexpected(stages.error());
  char line[256];
  std::snprintf(line, sizeof line,
                "task %s: a class of %d distinct programs, Mesa's shader cache off, grade --no-html with %d "
                "workers: %.2f s, %.1f submissions/s; peak RSS %.0f MB per worker\n",
                task.name.c_str(), (*graded)["submissions"].get<int>(), (*graded)["workers"].get<int>(),
                (*graded)["seconds"].get<double>(), (*graded)["per_second"].get<double>(),
                (*graded)["peak_rss_mb_per_worker"].get<double>());
  out << line;
  print_stages(out, json(), json(), (*stages)["steady"], json(), students.size());
  return json{{"task", task.name},
              {"grade", *graded},
              {"stages_per_submission", (*stages)["steady"]},
              {"session_peak_rss_mb", (*stages)["peak_rss_mb"]}};
}

// How the time to grade a class grows with its size (--scaling): classes of distinct programs
// (class_of) of each size, graded as at a deadline (`grade` as it runs by default, report.html
// and pictures, Mesa's shader cache off), timed from outside; a line fitted to them, read at
// 2,000 students and against the budgets (bench/plots.h). One class of the smallest size is
// graded first, untimed, so that every timed class finds the reference's renders on disk.
Result<json> scaling_curve(const spec::Task& task, const std::vector<runner::Sample>& all,
                           const BenchOptions& options, const std::string& cache_dir, const std::string& scratch,
                           std::ostream& out) {
  const std::vector<runner::Sample> corpus = corpus_of(task, all, options.quick);
  std::vector<int> sizes = options.class_sizes;
  if (sizes.empty()) sizes = options.quick ? std::vector<int>{3, 6} : std::vector<int>{25, 50, 100, 200};
  std::sort(sizes.begin(), sizes.end());
  const Environment no_mesa_cache = {{"MESA_SHADER_CACHE_DISABLE", "true"}};
  TaskContext c{task, corpus, options, cache_dir, scratch};
  const fs::path warm_root = fs::path(scratch) / "class-scale-warm";
  if (auto warm = grade_timed(c, warm_root, class_of(c, sizes.front(), warm_root, true, true).size(), no_mesa_cache,
                              "scale-warm", {});
      !warm)
    return std::unexpected(warm.error());
  json classes = json::array();
  std::vector<std::pair<double, double>> points;
  int workers = 0;
  out << "task " << task.name << ": time to grade a class of distinct programs (report.html and pictures, Mesa's "
         "shader cache off)\n";
  for (int size : sizes) {
    const fs::path root = fs::path(scratch) / ("class-scale-" + std::to_string(size));
    const std::size_t students = class_of(c, size, root, true, true).size();
    auto graded = grade_timed(c, root, students, no_mesa_cache, "scale-" + std::to_string(size), {});
    if (!graded) return std::unexpected(graded.error());
    workers = (*graded)["workers"].get<int>();
    const double seconds = (*graded)["seconds"].get<double>();
    points.emplace_back(static_cast<double>(students), seconds);
    classes.push_back({{"students", students}, {"seconds", seconds}, {"per_second", (*graded)["per_second"]},
                       {"peak_rss_mb_per_worker", (*graded)["peak_rss_mb_per_worker"]}});
    char line[256];
    std::snprintf(line, sizeof line, "  %5zu students: %7.2f s, %5.1f students/s\n", students, seconds,
                  (*graded)["per_second"].get<double>());
    out << line;
  }
  json result = {{"task", task.name}, {"workers", workers}, {"classes", classes}};
  if (const std::optional<Affine> fit = fit_affine(points)) {
    result["fit"] = {{"seconds", fit->a}, {"seconds_per_student", fit->b}};
    result["at_2000_students_seconds"] = fit->a + fit->b * kLargestClass;
    json within = json::array();
    char line[320];
    std::snprintf(line, sizeof line, "  fitted: %.1f s + %.1f ms a student; 2000 students: %.0f s (%.1f min)", fit->a,
                  fit->b * 1000, fit->a + fit->b * kLargestClass, (fit->a + fit->b * kLargestClass) / 60);
    out << line;
    for (double budget : kBudgets) {
      const std::optional<double> n = class_within(*fit, budget);
      within.push_back({{"budget_seconds", budget}, {"students", n ? json(*n) : json(nullptr)}});
      std::snprintf(line, sizeof line, "; within %.0f min: %s", budget / 60,
                    n ? (std::to_string(static_cast<long long>(*n)) + " students").c_str() : "none");
      out << line;
    }
    out << "\n";
    result["within"] = within;
  }
  return result;
}

// An instructor's own class (--class DIR), each student's program new to the session as at a
// deadline: `grade` of the folder as it runs by default, timed from outside; the same class
// through `xargs -P` of `grader check` (what a course without `grade` would script); the stage
// table of a worker's session over it; the bare minimum over the same programs, in alternating
// rounds with ours; and the students whose shaders cost the most, named.
Result<json> instructor_class(const spec::Task& task, const BenchOptions& options, const std::string& cache_dir,
                              const std::string& scratch, std::ostream& out) {
  std::vector<runner::Sample> students;
  for (const std::string& name : runner::list_students(options.class_dir))
    students.push_back({task.name, name, (fs::path(options.class_dir) / name).string(), "", Verdict::pass, {}, {}});
  if (students.empty())
    return fail("the class folder '" + options.class_dir + "' holds no student folders");
  TaskContext c{task, students, options, cache_dir, scratch};
  // Mesa's shader cache off throughout: else each phase would find the programs the one before
  // it compiled, and a deadline's class is new to the machine.
  const Environment fresh = {{"MESA_SHADER_CACHE_DISABLE", "true"}};
  auto graded = grade_timed(c, options.class_dir, students.size(), fresh, "class", {});
  if (!graded) return std::unexpected(graded.error());
  // The loop of `grader check`, one process per student, as many at once as `grade` has workers.
  const int workers = (*graded)["workers"].get<int>();
  const fs::path list = fs::path(scratch) / "class-folders.txt";
  {
    std::ofstream folders(list, std::ios::binary);
    for (const runner::Sample& s : students) folders << s.folder << '\0';
  }
  const ProcessRun loop = run_process({"xargs", "-0", "-P", std::to_string(workers), "-n", "1", "-a", list.string(),
                                       options.grader_binary, "check", task.spec_path, "--quiet", "--cache",
                                       cache_dir},
                                      fresh);
  // xargs: 123 when some check exited 1 to 125 (a student who fails: a verdict, not a failure).
  if (loop.exit_code != 0 && loop.exit_code != 123)
    return fail("the `xargs -P` loop of `grader check` exited with status " + std::to_string(loop.exit_code));
  const double n = static_cast<double>(students.size());
  auto first = warm_and_steady(c, fresh, /*corpus_unseen=*/true);
  if (!first) return std::unexpected(first.error());
  auto first_bare = bare_minimum(c, fresh);
  if (!first_bare) return std::unexpected(first_bare.error());
  const json& stages = *first;
  const json& bare = *first_bare;
  std::vector<double> ours, bares;
  if (Result<void> rounds = ratio_rounds(c, stages, bare, ours, bares, fresh, true); !rounds)
    return std::unexpected(rounds.error());
  json slow;
  // The slowest students, by the first round's time in the session, with their own draws'
  // time in the bare minimum beside it (what their shader alone costs).
  std::vector<std::pair<double, std::string>> by_time;
  std::map<std::string, double> bare_seconds;
  for (const json& s : bare["samples"]) bare_seconds[s["name"].get<std::string>()] = s["seconds"].get<double>();
  double class_seconds = 0;
  for (const json& s : stages["samples"]) {
    by_time.emplace_back(s["seconds"].get<double>(), s["name"].get<std::string>());
    class_seconds += s["seconds"].get<double>();
  }
  std::sort(by_time.rbegin(), by_time.rend());
  for (std::size_t i = 0; i < by_time.size() && i < 5; ++i)
    slow.push_back({{"student", by_time[i].second},
                    {"seconds", by_time[i].first},
                    {"share", class_seconds > 0 ? by_time[i].first / class_seconds : 0.0},
                    {"bare_seconds", bare_seconds[by_time[i].second]}});
  const double ours_ms = median(ours), bare_ms = median(bares);
  char line[512];
  std::snprintf(line, sizeof line, "task %s: the class in %s, %zu students\n", task.name.c_str(),
                options.class_dir.c_str(), students.size());
  out << line;
  std::snprintf(line, sizeof line,
                "  grade (report.html and its pictures), %d workers: %.2f s, %.1f students/s; peak RSS %.0f MB "
                "per worker\n",
                workers, (*graded)["seconds"].get<double>(), (*graded)["per_second"].get<double>(),
                (*graded)["peak_rss_mb_per_worker"].get<double>());
  out << line;
  std::snprintf(line, sizeof line,
                "  xargs -P %d of `grader check --quiet` (a process per student, no report written): %.2f s, "
                "%.1f students/s (%.2fx grade's time)\n",
                workers, loop.seconds, n / loop.seconds, loop.seconds / (*graded)["seconds"].get<double>());
  out << line;
  std::snprintf(line, sizeof line,
                "  per student in one session, each program new to it: ours %.1f ms, bare minimum %.1f ms "
                "(medians of %zu alternating rounds): ours/bare %.2fx\n",
                ours_ms, bare_ms, ours.size(), ours_ms / bare_ms);
  out << line;
  print_stages(out, json(), json(), stages["steady"], json(), students.size());
  out << "  slowest students (time in the session; their draws alone in the bare minimum):\n";
  for (const json& s : slow) {
    std::snprintf(line, sizeof line, "    %7.0f ms  %4.1f%% of the class  bare %6.0f ms  %s%s\n",
                  1000 * s["seconds"].get<double>(), 100 * s["share"].get<double>(),
                  1000 * s["bare_seconds"].get<double>(), s["student"].get<std::string>().c_str(),
                  s["seconds"].get<double>() >= 1.0 ? " (a second or more: worth a look before the deadline)" : "");
    out << line;
  }
  return json{{"task", task.name},
              {"folder", options.class_dir},
              {"students", students.size()},
              {"grade", *graded},
              {"check_loop", {{"workers", workers}, {"seconds", loop.seconds}, {"per_second", n / loop.seconds},
                              {"peak_rss_mb", loop.peak_rss_mb}}},
              {"stages_per_student", stages["steady"]},
              {"ratio_rounds", {{"ours_per_student_ms", ours}, {"bare_per_student_ms", bares}}},
              {"ours_over_bare", ours_ms / bare_ms},
              {"slowest", slow}};
}

// `grader mutate TASK` as a person runs it, a fresh process timed from outside: once with an
// empty render cache, then `runs` times with it warm, with one worker and with `workers`. The
// mutants' count and the time of each round come from its JSON.
Result<json> mutate_timing(const spec::Task& task, const BenchOptions& options, const std::string& scratch,
                           std::ostream& out) {
  const int workers = options.workers > 0 ? options.workers : runner::WorkerPool::cores();
  const int runs = options.mutate_runs > 0 ? options.mutate_runs : (options.quick ? 1 : 3);
  const std::string cache = (fs::path(scratch) / ("mutate-cache-" + task.name)).string();
  const std::string figures = (fs::path(scratch) / "mutate.json").string();
  std::error_code ec;
  fs::remove_all(cache, ec);
  struct Timed {
    double seconds;
    json figures;
  };
  auto once = [&](int w) -> Result<Timed> {
    const ProcessRun run = run_process({options.grader_binary, "mutate", task.spec_path, "--json", figures,
                                        "--workers", std::to_string(w), "--cache", cache});
    // 1: a blind spot, which is a finding, not a failure of the run.
    if (run.exit_code != 0 && run.exit_code != 1)
      return fail("`grader mutate` exited with status " + std::to_string(run.exit_code));
    std::ifstream in(figures);
    json j = json::parse(in, nullptr, false);
    if (!j.is_array() || j.empty()) return fail("`grader mutate` wrote no figures to " + figures);
    return Timed{run.seconds, j[0]};
  };
  auto cold = once(workers);
  if (!cold) return std::unexpected(cold.error());
  const json& f = cold->figures;
  json result = {{"task", task.name},
                 {"mutants", f["mutants"].size()},
                 {"killed", f["all"]["killed"]},
                 {"cold_cache", {{"workers", workers}, {"seconds", cold->seconds}}},
                 {"warm_cache", json::array()}};
  char line[256];
  std::snprintf(line, sizeof line, "task %s: `grader mutate`, %zu mutants, fresh processes, %d run%s each\n",
                task.name.c_str(), f["mutants"].size(), runs, runs == 1 ? "" : "s");
  out << line;
  std::snprintf(line, sizeof line, "  %-8s %9s %7s %7s %10s %11s %9s %9s\n", "workers", "median s", "min s",
                "max s", "mutants/s", "task round", "battery", "floor");
  out << line;
  std::vector<int> counts = {1};
  if (workers != 1) counts.push_back(workers);
  for (int w : counts) {
    std::vector<double> times, task_round, battery, floor;
    for (int i = 0; i < runs; ++i) {
      auto timed = once(w);
      if (!timed) return std::unexpected(timed.error());
      times.push_back(timed->seconds);
      const json& rounds = timed->figures["rounds_seconds"];
      task_round.push_back(rounds["task"].get<double>());
      battery.push_back(rounds["battery"].get<double>());
      floor.push_back(rounds["strict"].get<double>());
    }
    const double m = median(times);
    const double n = static_cast<double>(f["mutants"].size());
    const auto [least, most] = std::minmax_element(times.begin(), times.end());
    result["warm_cache"].push_back(
        {{"workers", w},
         {"runs", runs},
         {"median_s", m},
         {"min_s", *least},
         {"max_s", *most},
         {"mutants_per_second", n / m},
         {"median_round_s",
          {{"task", median(task_round)}, {"battery", median(battery)}, {"strict", median(floor)}}}});
    std::snprintf(line, sizeof line, "  %-8d %9.2f %7.2f %7.2f %10.1f %11.2f %9.2f %9.2f\n", w, m, *least,
                  *most, n / m, median(task_round), median(battery), median(floor));
    out << line;
  }
  std::snprintf(line, sizeof line, "  empty render cache, %d workers: %.2f s\n", workers, cold->seconds);
  out << line;
  fs::remove_all(cache, ec);
  return result;
}

}  // namespace

namespace {

// The comma-separated items of `text`, empty ones left out.
std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::string item;
  for (char ch : text + ",") {
    if (ch != ',') {
      item += ch;
    } else if (!item.empty()) {
      items.push_back(item);
      item.clear();
    }
  }
  return items;
}

// A whole number as std::stoi reads one, all of `text`: blanks before it, then a sign, then
// digits; nothing when that is not all of it or the number is out of int's range.
std::optional<int> whole_number(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\n\v\f\r");
  if (first == std::string_view::npos) return std::nullopt;
  text.remove_prefix(first);
  if (text.front() == '+') {
    text.remove_prefix(1);
    if (text.empty() || text.front() == '-') return std::nullopt;
  }
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// The whole numbers of the list `text` appended to `into`; a problem at the first that is not
// one (`what` names them).
Result<void> numbers(const std::string& text, const char* what, std::vector<int>& into) {
  for (const std::string& item : split_list(text)) {
    const std::optional<int> value = whole_number(item);
    if (!value) return fail(std::string("bad ") + what + " '" + item + "' (a whole number)");
    into.push_back(*value);
  }
  return {};
}

}  // namespace

Result<void> parse_lists(BenchOptions& o, const std::string& axes, const std::string& resolutions,
                         const std::string& backends, const std::string& threads, const std::string& class_sizes) {
  if (Result<void> read = numbers(class_sizes, "class size", o.class_sizes); !read) return read;
  for (const std::string& axis : split_list(axes)) {
    if (axis == "all")
      o.sweep.assign(std::begin(kSweepAxes), std::end(kSweepAxes));
    else if (axis != "none")
      o.sweep.push_back(axis);
  }
  if (!backends.empty()) o.backends = split_list(backends);
  if (Result<void> read = numbers(resolutions, "resolution", o.resolutions); !read) return read;
  return numbers(threads, "thread count", o.threads);
}

Result<void> validate(BenchOptions& o) {
  for (const std::string& name : o.tasks)
    if (auto task = load_task(name); !task) return std::unexpected(task.error());
  for (const std::string& axis : o.sweep)
    if (std::find(std::begin(kSweepAxes), std::end(kSweepAxes), axis) == std::end(kSweepAxes))
      return fail("unknown sweep axis '" + axis + "' (choose resolution, scenes, backend, threads or all)");
  for (int r : o.resolutions)
    if (r < 1 || r > 4096) return fail("bad resolution " + std::to_string(r) + " (1 to 4096 pixels)");
  for (int t : o.threads)
    if (t < 0 || t > 64) return fail("bad llvmpipe thread count " + std::to_string(t) + " (0 to 64)");
  for (int n : o.class_sizes)
    if (n < 1 || n > 100000) return fail("bad class size " + std::to_string(n) + " (1 to 100000 students)");
  if (!o.class_sizes.empty() && !o.scaling) return fail(std::string("--class-sizes needs --scaling"));
  if (o.scaling && std::set<int>(o.class_sizes.begin(), o.class_sizes.end()).size() == 1)
    return fail(std::string("--class-sizes needs two sizes or more to draw a line through"));
  for (const std::string& b : o.backends)
    if (b != "softpipe" && !engine::parse_backend(b))
      return fail("unknown backend '" + b + "' (choose egl, egl-device, osmesa or softpipe)");
  if (!o.class_dir.empty()) {
    std::error_code ec;
    if (!fs::is_directory(o.class_dir, ec)) return fail("the class folder '" + o.class_dir + "' does not exist");
    if (o.tasks.size() != 1) return fail(std::string("--class needs exactly one task, the one the class is graded by"));
    if (o.scaling || !o.plots_dir.empty())
      return fail(std::string("--class times that class and nothing else: give --scaling and --plots without it"));
  }
  if (o.bulk_submissions < 0 || o.latency_runs < 0 || o.naive_renders < 0 || o.workers < 0 ||
      o.mutate_runs < 0)
    return fail(std::string("counts must not be negative"));
  return {};
}

Result<json> run(const BenchOptions& options, std::ostream& out) {
  std::vector<std::string> names = options.tasks.empty() ? list_tasks() : options.tasks;
  if (names.empty()) return fail(std::string("no tasks found"));
  auto samples = runner::find_samples(options.samples_root);
  if (!samples) return std::unexpected(samples.error());
  const std::string scratch = temp_dir("scratch");
  const std::string cache = temp_dir("cache");
  if (scratch.empty() || cache.empty()) return fail(std::string("cannot make a temporary folder"));
  struct Cleanup {
    std::string a, b;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(a, ec);
      fs::remove_all(b, ec);
    }
  } cleanup{scratch, cache};

  json result;
  result["machine"] = {{"cores", sysconf(_SC_NPROCESSORS_ONLN)}};
  result["quick"] = options.quick;
  result["tasks"] = json::array();
  result["sweep"] = json::array();
  std::vector<spec::Task> tasks;
  for (const std::string& name : names) {
    auto task = load_task(name);
    if (!task) return std::unexpected(task.error());
    tasks.push_back(std::move(*task));
  }
  if (!options.class_dir.empty()) {
    auto measured = instructor_class(tasks.front(), options, cache, scratch, out);
    if (!measured) return fail("task " + tasks.front().name + ": " + measured.error().message);
    result["class"] = *measured;
    out << std::flush;
    return result;
  }
  if (!options.sweep_only) {
    for (const spec::Task& task : tasks) {
      auto r = bench_task(task, *samples, options, cache, scratch, out);
      if (!r) return fail("task " + task.name + ": " + r.error().message);
      result["tasks"].push_back(*r);
    }
    // One line per task, then the targets.
    out << "\nsummary (medians of this run)\n";
    char line[512];
    std::snprintf(line, sizeof line, "  %-10s %10s %10s %10s %10s %10s %10s\n", "task", "check ms", "bulk /s",
                  "worker MB", "ours/bare", "naive/ours", "steady ms");
    out << line;
    for (const json& r : result["tasks"]) {
      std::snprintf(
          line, sizeof line, "  %-10s %10.0f %10.1f %10.0f %10.2f %10.0f %10.1f\n",
          r["task"].get<std::string>().c_str(), r["check_latency"]["warm_cache"]["median_ms"].get<double>(),
          r["bulk"]["per_second"].get<double>(), r["bulk"]["peak_rss_mb_per_worker"].get<double>(),
          r["ratios"]["ours_over_bare_per_submission"].get<double>(),
          r["ratios"]["naive_over_ours_check"].get<double>(), r["stages"]["steady"]["total"].get<double>());
      out << line;
    }
    for (const json& r : result["tasks"])
      if (r["task"] == "phong") result["targets"] = targets(r, out);
  }
  // The measurements made of each task when asked for, each under its key.
  auto each_task = [&](bool wanted, const char* key, const auto& measure) -> Result<void> {
    result[key] = json::array();
    for (const spec::Task& task : tasks) {
      if (!wanted) break;
      auto measured = measure(task);
      if (!measured) return fail("task " + task.name + ": " + measured.error().message);
      result[key].push_back(*measured);
    }
    return {};
  };
  if (Result<void> r = each_task(options.distinct, "distinct",
                                 [&](const spec::Task& t) { return distinct_class(t, *samples, options, cache, scratch, out); });
      !r)
    return std::unexpected(r.error());
  if (Result<void> r = each_task(options.scaling, "scaling",
                                 [&](const spec::Task& t) { return scaling_curve(t, *samples, options, cache, scratch, out); });
      !r)
    return std::unexpected(r.error());
  if (Result<void> r = each_task(options.mutate, "mutate",
                                 [&](const spec::Task& t) { return mutate_timing(t, options, scratch, out); });
      !r)
    return std::unexpected(r.error());
  for (const spec::Task& task : tasks) {
    if (options.sweep.empty()) break;
    auto swept = sweep_task(task, *samples, options, cache, out);
    if (!swept) return fail("task " + task.name + ": " + swept.error().message);
    result["sweep"].push_back(*swept);
  }
  if (!options.plots_dir.empty())
    if (Result<void> drawn = write_plots(result, options.plots_dir, out); !drawn) return std::unexpected(drawn.error());
  out << std::flush;
  return result;
}

}  // namespace grader::bench
