// The command-line tool: argument parsing and exit codes only (docs/report.md sections 1 and 2).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "core/input_file.h"
#include "grader/grader.h"
#include "report/gradescope.h"
#include "report/html.h"
#include "report/json.h"
#include "report/junit.h"
#include "report/summary.h"
#include "report/text.h"
#include "runner/bulk.h"
#include "runner/isolate.h"
#include "runner/samples.h"
#include "runner/unfinished.h"
#include "runner/verify.h"
#include "spec/task.h"

namespace {

namespace fs = std::filesystem;
using grader::runner::IsolationResult;

constexpr int kPass = 0, kFail = 1, kGraderError = 2;

int grader_error(const std::string& message) {
  std::cerr << "grader: " << message << "\n";
  return kGraderError;
}

// Whether a file is there; a path the filesystem refuses counts as not there.
bool file_exists(const fs::path& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

// Writes the report where it was asked for and prints the summary; returns the exit code.
int deliver(const grader::Report& report, const std::string& json_path, const std::string& out_dir,
            bool quiet, const std::string& gradescope_path) {
  const std::string json = grader::report::dump_json(grader::report::to_json(report));
  if (!json_path.empty()) {
    if (json_path == "-")
      std::cout << json;
    else if (std::string e = grader::report::write_file_atomically(json_path, json); !e.empty())
      return grader_error(e);
  }
  const std::string html_path = out_dir.empty() ? "" : (fs::path(out_dir) / "report.html").string();
  if (!out_dir.empty()) {
    if (std::string e =
            grader::report::write_file_atomically((fs::path(out_dir) / "report.json").string(), json);
        !e.empty())
      return grader_error(e);
    if (std::string e =
            grader::report::write_file_atomically(html_path, grader::report::submission_html(report));
        !e.empty())
      return grader_error(e);
  }
  if (!gradescope_path.empty())
    if (std::string e = grader::report::write_file_atomically(
            gradescope_path, grader::report::dump_json(grader::report::gradescope_results(report)));
        !e.empty())
      return grader_error(e);
  if (!quiet && json_path != "-") {
    std::cout << grader::report::summary(report, isatty(STDOUT_FILENO) != 0);
    if (!html_path.empty())
      std::cout << "report with pictures: " << html_path << "\n";
    else if (report.verdict == grader::Verdict::fail)
      std::cout << "to see where it differs: add --out DIR, then open DIR/report.html\n";
  }
  std::cout << std::flush;
  return report.verdict == grader::Verdict::pass ? kPass : kFail;
}

// How many times Ctrl-C (or SIGTERM) came: `grade` finishes what is in flight after the first
// and stops at once after the second.
volatile int g_stop = 0;
extern "C" void on_interrupt(int) { g_stop = g_stop + 1; }

struct CheckArgs {
  std::string task, folder, vertex, fragment, json_path, out_dir, backend = "egl", gradescope;
  bool watch = false, exr = false;
  int resolution = 0;
  double timeout = 60;
  int memory_mb = static_cast<int>(grader::kDefaultMemoryBytes >> 20);
  bool quiet = false;
  std::string cache_dir = grader::default_cache_dir();
  bool no_cache = false;
};

// Why a grading child that did not exit on its own ended.
grader::runner::Unfinished unfinished_why(const IsolationResult& ended) {
  if (ended.ending == IsolationResult::Ending::timed_out) return grader::runner::Unfinished::timed_out;
  return ended.out_of_memory ? grader::runner::Unfinished::out_of_memory
                             : grader::runner::Unfinished::crashed;
}

int run_check(const CheckArgs& a) {
  auto task = grader::load_task(a.task);
  if (!task) return grader_error(grader::format_problem(task.error()));
  auto backend = grader::engine::parse_backend(a.backend);
  if (!backend) return grader_error(backend.error());
  grader::Submission submission;
  if (!a.folder.empty()) {
    if (!a.vertex.empty() || !a.fragment.empty())
      return grader_error("give either a SUBMISSION folder or --vert and --frag, not both");
    std::error_code ec;
    if (!fs::is_directory(a.folder, ec)) {
      const std::string kind = grader::not_a_regular_file(a.folder);
      if (kind.empty())  // a file: the usual slip is to give one of the shaders
        return grader_error("'" + a.folder + "' is a file; give the folder that holds " + task->vertex_file +
                            " and " + task->fragment_file + ", or give the files with --vert and --frag");
      return grader_error("the submission folder '" + a.folder + "' " + kind);
    }
    submission.folder = a.folder;
  } else {
    if (a.vertex.empty() || a.fragment.empty())
      return grader_error("give a SUBMISSION folder, or both --vert FILE and --frag FILE");
    submission.vertex_path = a.vertex;
    submission.fragment_path = a.fragment;
  }
  grader::CheckOptions options;
  options.backend = *backend;
  options.resolution = a.resolution;
  options.out_dir = a.out_dir;
  options.exr = a.exr;
  options.cache_dir = a.no_cache ? "" : a.cache_dir;
  const std::size_t memory = static_cast<std::size_t>(a.memory_mb) << 20;
  if (std::string problem =
          grader::spec::memory_problem(*task, a.resolution > 0 ? a.resolution : task->resolution, memory);
      !problem.empty())
    return grader_error(problem + (a.resolution > 0 ? " (lower --resolution, or raise --memory-mb)"
                                                    : " (raise --memory-mb, or give 0 for no limit)"));
  auto work = [&](const std::function<void()>& ready) -> int {
    auto report = grader::check(*task, submission, options, ready);
    if (!report) return grader_error(grader::runner::with_memory_hint(report.error().message, memory));
    return deliver(*report, a.json_path, a.out_dir, a.quiet, a.gradescope);
  };
  if (a.watch) {
    // Grade again each time a shader file is saved, until Ctrl-C.
    const std::string files[2] = {
        submission.folder.empty() ? a.vertex : (fs::path(submission.folder) / task->vertex_file).string(),
        submission.folder.empty() ? a.fragment
                                  : (fs::path(submission.folder) / task->fragment_file).string()};
    auto stamp = [&] {
      std::string s;
      for (const std::string& file : files) {
        std::error_code ec;
        const auto time = fs::last_write_time(file, ec);
        s += ec ? "-" : std::to_string(time.time_since_epoch().count());
        s += "/" + std::to_string(fs::file_size(file, ec));
      }
      return s;
    };
    std::signal(SIGINT, on_interrupt);
    std::string seen;
    while (!g_stop) {
      if (const std::string now = stamp(); now != seen) {
        seen = now;
        const IsolationResult ended = grader::runner::run_isolated(work, {a.timeout, memory});
        if (ended.ending == IsolationResult::Ending::slow_start ||
            ended.ending == IsolationResult::Ending::not_started)
          grader_error(ended.message);
        else if (ended.ending != IsolationResult::Ending::exited)
          deliver(grader::runner::unfinished_report(*task, a.folder, unfinished_why(ended), a.timeout,
                                                    ended.message),
                  a.json_path, a.out_dir, a.quiet, a.gradescope);
        std::cout << "watching " << files[0] << " and " << files[1] << " (Ctrl-C to stop)\n" << std::flush;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    return kPass;
  }
  if (a.timeout <= 0 && a.memory_mb == 0) return work({});
  // The grading runs in a child process: an endless loop, a crash or running out of memory ends
  // only the child.
  const IsolationResult ended = grader::runner::run_isolated(work, {a.timeout, memory});
  switch (ended.ending) {
    case IsolationResult::Ending::exited:
      return ended.exit_code;
    case IsolationResult::Ending::not_started:
    case IsolationResult::Ending::slow_start:  // the grader's own start-up, not the student's
      return grader_error(ended.message);
    case IsolationResult::Ending::timed_out:
    case IsolationResult::Ending::crashed:
      break;
  }
  const std::string shown = submission.folder.empty() ? a.vertex + " " + a.fragment : submission.folder;
  return deliver(
      grader::runner::unfinished_report(*task, shown, unfinished_why(ended), a.timeout, ended.message),
      a.json_path, a.out_dir, a.quiet, a.gradescope);
}

std::string join(const std::set<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ",") + item;
  return "[" + out + "]";
}

int run_verify(std::vector<std::string> tasks, const std::string& samples_root,
               const std::string& backend_name, const std::string& junit_path, const std::string& cache_dir,
               bool colour, const std::vector<std::string>& scenes) {
  auto backend = grader::engine::parse_backend(backend_name);
  if (!backend) return grader_error(backend.error());
  if (tasks.empty()) tasks = grader::list_tasks();
  if (tasks.empty()) return grader_error("no tasks found");
  auto samples = grader::runner::find_samples(samples_root);
  if (!samples) return grader_error(grader::format_problem(samples.error()));
  auto paint = [&](const char* code, const std::string& text) {
    return colour ? std::string("\033[") + code + "m" + text + "\033[0m" : text;
  };
  auto mark = [&](bool ok) { return ok ? paint("32", "ok  ") : paint("31;1", "BAD "); };
  grader::CheckOptions options;
  options.backend = *backend;
  options.cache_dir = cache_dir;
  std::size_t total = 0, failed = 0;
  std::vector<grader::report::JUnitCase> junit;
  for (const std::string& name : tasks) {
    auto task = grader::load_task(name);
    if (!task) return grader_error(grader::format_problem(task.error()));
    std::cout << "task " << task->name << ": samples\n";
    grader::runner::VerifyCallbacks callbacks;
    bool mistakes_heading = false;
    callbacks.on_row = [&](const grader::runner::VerifyRow& row) {
      ++total;
      if (!row.outcome.matches) ++failed;
      char line[512];
      std::snprintf(line, sizeof line, "  %-44s %-16s %-22s %6.0f ms", row.sample.name.c_str(),
                    row.outcome.got_verdict.c_str(), join(row.outcome.got_wrong).c_str(), row.seconds * 1000);
      std::string failure;
      if (!row.outcome.matches) {
        failure = "expected " + row.sample.verdict + " " + join(row.sample.wrong);
        if (row.sample.codes && *row.sample.codes != row.outcome.got_codes)
          failure += ", codes " + join(*row.sample.codes) + ", got " + join(row.outcome.got_codes);
      }
      std::cout << mark(row.outcome.matches) << line << (failure.empty() ? "" : "  (" + failure + ")") << "\n"
                << std::flush;
      junit.push_back({task->name, "sample " + row.sample.name, failure, row.seconds});
    };
    callbacks.on_mistake = [&](const grader::runner::MistakeRow& row) {
      if (!mistakes_heading) std::cout << "task " << task->name << ": mistake library\n";
      mistakes_heading = true;
      ++total;
      if (!row.ok()) ++failed;
      std::set<std::string> expected;
      for (grader::spec::Term term : row.mistake.terms) expected.insert(grader::spec::term_name(term));
      char line[512];
      std::snprintf(line, sizeof line, "  %-44s %-16s %-22s %6.0f ms", row.mistake.code.c_str(),
                    row.got_verdict.c_str(), join(row.got_wrong).c_str(), row.seconds * 1000);
      std::string failure;
      if (!row.detected)
        failure = "not detected: expected fail " + join(expected);
      else if (!row.named)
        failure = "detected, but the report does not name " + row.mistake.code;
      std::cout << mark(row.ok()) << line << (failure.empty() ? "" : "  (" + failure + ")") << "\n"
                << std::flush;
      junit.push_back({task->name, "mistake " + row.mistake.code, failure, row.seconds});
    };
    bool oracle_heading = false;
    callbacks.on_oracle = [&](const grader::runner::OracleRow& row) {
      if (!oracle_heading)
        std::cout << "task " << task->name << ": reference against the CPU oracle (double precision)\n";
      oracle_heading = true;
      ++total;
      if (!row.ok) ++failed;
      char line[512];
      std::snprintf(line, sizeof line,
                    "  %-30s %-18s %6.3f%% beyond tolerance, worst excess %.4f, coverage %.3f%%",
                    row.setup.c_str(), row.pass.c_str(), row.fail_fraction * 100, row.worst_excess,
                    row.coverage_mismatch * 100);
      std::cout << mark(row.ok) << line << "\n";
      junit.push_back(
          {task->name, "oracle " + row.setup + " " + row.pass, row.ok ? "" : std::string(line), 0});
    };
    auto verified = grader::runner::verify_task(*task, *samples, options, callbacks, scenes);
    if (!verified) return grader_error(verified.error().message);
    if (verified->oracle.empty())
      std::cout << "task " << task->name
                << ": no CPU oracle: it knows the lighting models of the shipped tasks by their names "
                   "(docs/tasks.md section 2), and this task has another name\n";
    if (!verified->mistakes.empty()) {
      // Which scene detects which mistake.
      std::cout << "task " << task->name << ": scenes that detect each mistake\n";
      for (std::size_t s = 0; s < verified->setups.size(); ++s)
        std::cout << "  " << std::string(46, ' ') << std::string(2 * s, ' ') << "."
                  << " " << verified->setups[s] << "\n";
      for (const grader::runner::MistakeRow& row : verified->mistakes) {
        char line[128];
        std::snprintf(line, sizeof line, "  %-44s ", row.mistake.code.c_str());
        std::cout << line;
        for (const std::string& setup : verified->setups) {
          const bool here =
              std::find(row.detected_by.begin(), row.detected_by.end(), setup) != row.detected_by.end();
          std::cout << (here ? " X" : " .");
        }
        std::cout << "\n";
      }
      for (const std::string& scene : verified->redundant)
        std::cout << "  redundant: scene " << scene << " detects no mistake that another scene does not\n";
      if (verified->droppable_together.size() > 1) {
        std::string list;
        for (const std::string& scene : verified->droppable_together)
          list += (list.empty() ? "" : ", ") + scene;
        std::cout << "  together, these scenes could go with no mistake undetected: " << list
                  << " (hard cases are there for stability, not detection)\n";
      }
    }
  }
  std::cout << (total - failed) << " passed, " << failed << " failed\n";
  if (!junit_path.empty())
    if (std::string e = grader::report::write_file_atomically(junit_path, grader::report::junit_xml(junit));
        !e.empty())
      return grader_error(e);
  return failed == 0 ? kPass : kFail;
}

// summary<suffix>.json and .csv in `dir`; index.html too for the whole class (no suffix). A
// shard's summary says which shard it is, so that `merge` can tell when one is missing.
int write_summary(const std::string& dir, const std::string& suffix, const grader::spec::Task& task,
                  const std::vector<grader::report::StudentRow>& rows, int shard_index = 0,
                  int shard_count = 1) {
  const fs::path base = fs::path(dir) / ("summary" + suffix);
  nlohmann::json summary = grader::report::class_summary(task.name, rows);
  if (shard_count > 1) summary["shard"] = {{"index", shard_index}, {"count", shard_count}};
  if (std::string e =
          grader::report::write_file_atomically(base.string() + ".json", grader::report::dump_json(summary));
      !e.empty())
    return grader_error(e);
  if (suffix.empty())
    if (std::string e = grader::report::write_file_atomically((fs::path(dir) / "index.html").string(),
                                                              grader::report::class_index_html(task, rows));
        !e.empty())
      return grader_error(e);
  if (std::string e =
          grader::report::write_file_atomically(base.string() + ".csv", grader::report::class_csv(rows));
      !e.empty())
    return grader_error(e);
  return kPass;
}

// "K/N" with 0 <= K < N, and nothing else.
bool parse_shard(const std::string& text, int& index, int& count) {
  int used = 0;
  if (std::sscanf(text.c_str(), "%d/%d%n", &index, &count, &used) != 2) return false;
  return static_cast<std::size_t>(used) == text.size() && text.find_first_of(" +-") == std::string::npos &&
         count >= 1 && index >= 0 && index < count;
}

// The summaries the shards of a `grade --shard K/N` run wrote into `dir`: an error when one of
// them is missing, or they disagree on N, so that `merge` never builds a class summary of part
// of a class. `shard_students` is the number of students the shards graded together (0: no
// shard summaries, the run was not sharded).
std::string check_shards(const std::string& dir, std::size_t& shard_students) {
  shard_students = 0;
  std::map<int, int> counts;  // index -> count
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    int index = 0, used = 0;
    if (std::sscanf(name.c_str(), "summary.%d.json%n", &index, &used) != 1 ||
        static_cast<std::size_t>(used) != name.size())
      continue;
    try {
      std::ifstream in(entry.path());
      const nlohmann::json j = nlohmann::json::parse(in);
      counts[index] = j.at("shard").at("count").get<int>();
      shard_students += j.at("students").get<std::size_t>();
    } catch (...) {
      return entry.path().string() +
             " is not a shard summary of `grader grade --shard`; remove it, or grade "
             "that shard again";
    }
  }
  if (counts.empty()) return "";
  const int count = counts.begin()->second;
  for (const auto& [index, n] : counts)
    if (n != count)
      return "the shard summaries in " + dir + " disagree: summary." + std::to_string(index) +
             ".json is one of " + std::to_string(n) + " shards, summary." +
             std::to_string(counts.begin()->first) + ".json one of " + std::to_string(count) +
             "; remove the summaries of the older run and grade again";
  std::string missing;
  int absent = 0;
  for (int k = 0; k < count; ++k)
    if (!counts.contains(k)) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(count);
      ++absent;
    }
  if (absent > 0)
    return (absent == 1 ? "shard " + missing + " has not finished (no summary of it in "
                        : "shards " + missing + " have not finished (no summary of them in ") +
           dir + "); run `grader grade ... --shard K/N` for each, then merge again";
  return "";
}

// The class summary from every report under `dir` (after shards have run, on any machine).
int run_merge(const std::string& dir) {
  std::vector<grader::report::StudentRow> rows;
  std::string task;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return grader_error("the results folder '" + dir + "' does not exist");
  std::size_t shard_students = 0;
  if (std::string problem = check_shards(dir, shard_students); !problem.empty()) return grader_error(problem);
  std::vector<std::string> students;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (std::error_code entry_ec;
        entry.is_directory(entry_ec) && fs::exists(entry.path() / "report.json", entry_ec))
      students.push_back(entry.path().filename().string());
  std::sort(students.begin(), students.end());
  for (const std::string& student : students) {
    const std::string path = (fs::path(dir) / student / "report.json").string();
    grader::runner::StudentResult r;
    if (!grader::runner::read_result(path, r))
      return grader_error(path + " is not a whole report; grade that student again");
    if (!task.empty() && r.task != task)
      return grader_error(path + " is a report for task '" + r.task + "', the others are for '" + task + "'");
    task = r.task;
    rows.push_back({student, r.verdict, r.score, r.max_score, r.wrong, r.codes,
                    file_exists(fs::path(dir) / student / "report.html")});
  }
  if (rows.empty()) return grader_error("no reports under " + dir);
  if (shard_students > rows.size())
    return grader_error("the shards graded " + std::to_string(shard_students) + " students, but " + dir +
                        " holds " + std::to_string(rows.size()) + " reports; grade the missing ones again");
  // The task's mistake library words the class index; without the task here, its codes do.
  grader::spec::Task spec;
  spec.name = task;
  if (auto loaded = grader::load_task(task)) spec = *loaded;
  if (int code = write_summary(dir, "", spec, rows); code != kPass) return code;
  std::cout << rows.size() << " reports: summary.json, summary.csv and index.html in " << dir << "\n";
  return kPass;
}

struct GradeArgs {
  std::string task, root, out_dir, backend = "egl", shard = "0/1", junit;
  int workers = 0;
  double timeout = 60;
  int memory_mb = static_cast<int>(grader::kDefaultMemoryBytes >> 20);
  std::string cache_dir = grader::default_cache_dir();
  bool no_cache = false;
  bool gradescope = false;
  bool no_html = false;
};

int run_grade(const GradeArgs& a) {
  grader::runner::GradeOptions options;
  if (!parse_shard(a.shard, options.shard_index, options.shard_count))
    return grader_error("--shard takes K/N with 0 <= K < N, e.g. --shard 2/8 (got '" + a.shard + "')");
  auto task = grader::load_task(a.task);
  if (!task) return grader_error(grader::format_problem(task.error()));
  auto backend = grader::engine::parse_backend(a.backend);
  if (!backend) return grader_error(backend.error());
  options.check.backend = *backend;
  options.check.cache_dir = a.no_cache ? "" : a.cache_dir;
  options.out_dir = a.out_dir;
  options.workers = a.workers;
  options.gradescope = a.gradescope;
  options.html = !a.no_html;
  options.timeout_seconds = a.timeout;
  options.memory_bytes = static_cast<std::size_t>(a.memory_mb) << 20;
  if (std::string problem = grader::spec::memory_problem(*task, task->resolution, options.memory_bytes);
      !problem.empty())
    return grader_error(problem + " (raise --memory-mb, or give 0 for no limit)");
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const bool tty = isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  std::size_t resumed = 0;
  using Event = grader::runner::GradeProgress::Event;
  auto progress = [&](const grader::runner::GradeProgress& p) {
    if (p.event == Event::resumed) {
      resumed = p.done;
      std::cerr << "resuming: " << p.done << " of " << p.total << " already graded";
      if (p.stale > 0)
        std::cerr << "; " << p.stale << " graded again (their files or the task changed since)";
      std::cerr << "\n";
      return;
    }
    if (p.event == Event::stopping) {
      std::cerr << (tty ? "\n" : "") << "stopping after the " << p.in_flight << " submission"
                << (p.in_flight == 1 ? "" : "s") << " in flight; Ctrl-C again to stop now\n"
                << std::flush;
      return;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = elapsed > 0 ? static_cast<double>(p.done - resumed) / elapsed : 0;
    const double left = rate > 0 ? static_cast<double>(p.total - p.done) / rate : 0;
    char line[512];
    std::snprintf(line, sizeof line, "[%zu/%zu] %.1f/s, %.0f s left  %s: %s (%.1f)", p.done, p.total, rate,
                  left, p.last->student.c_str(), p.last->verdict.c_str(), p.last->score);
    if (tty)
      std::cerr << "\r\033[K" << line << std::flush;
    else
      std::cerr << line << "\n";
  };
  auto results = grader::runner::grade_class(*task, a.root, options, progress, &g_stop);
  if (tty) std::cerr << "\n";
  if (!results) return grader_error(results.error().message);
  std::vector<grader::report::StudentRow> rows;
  for (const grader::runner::StudentResult& r : *results)
    rows.push_back({r.student, r.verdict, r.score, r.max_score, r.wrong, r.codes,
                    file_exists(fs::path(a.out_dir) / r.student / "report.html")});
  const std::string suffix = options.shard_count > 1 ? "." + std::to_string(options.shard_index) : "";
  if (int code = write_summary(a.out_dir, suffix, *task, rows, options.shard_index, options.shard_count);
      code != kPass)
    return code;
  if (!a.junit.empty()) {
    std::vector<grader::report::JUnitCase> cases;
    for (const grader::runner::StudentResult& r : *results) {
      std::string failure;
      if (r.verdict != "pass") {
        failure = r.verdict;
        for (const std::string& code : r.codes) failure += " " + code;
      }
      cases.push_back({task->name, r.student, failure, r.seconds});
    }
    if (std::string e = grader::report::write_file_atomically(a.junit, grader::report::junit_xml(cases));
        !e.empty())
      return grader_error(e);
  }
  std::map<std::string, std::size_t> verdicts;
  for (const auto& row : rows) ++verdicts[row.verdict];
  std::cout << rows.size() << " submissions:";
  for (const auto& [verdict, count] : verdicts) std::cout << " " << count << " " << verdict;
  std::cout << "\nreports and summary" << suffix << ".json, summary" << suffix << ".csv"
            << (suffix.empty() ? ", index.html" : "") << " in " << a.out_dir << "\n";
  return kPass;
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"Grades GLSL lighting assignments term by term."};
  app.require_subcommand(1);

  CheckArgs a;
  CLI::App* check = app.add_subcommand("check", "Grade one submission.");
  check->add_option("TASK", a.task, "task folder, or the name of one under tasks/")->required();
  check->add_option("SUBMISSION", a.folder, "folder holding the shader files the task names");
  check->add_option("--vert", a.vertex, "the vertex shader file");
  check->add_option("--frag", a.fragment, "the fragment shader file");
  check->add_option("--json", a.json_path, "write the JSON report here ('-': standard output)");
  check->add_option("--out", a.out_dir,
                    "write report.json, report.html and the pictures of every scene into this folder");
  check->add_flag("--exr", a.exr, "with --out: float EXR files of the renders and tolerances too");
  check->add_option("--backend", a.backend, "egl (default), egl-device or osmesa");
  check->add_option("--resolution", a.resolution, "render size in pixels (default: the task's)")
      ->check(CLI::Range(16, 2048));
  check
      ->add_option("--timeout", a.timeout, "seconds before grading is stopped (verdict timeout); 0: no limit")
      ->check(CLI::Range(0.0, 86400.0));
  check
      ->add_option(
          "--memory-mb", a.memory_mb,
          "address-space limit of the grading process, MiB; 0: no limit (verdict crash when reached)")
      ->check(CLI::Range(0, 1 << 20))
      ->capture_default_str();
  check->add_flag("--quiet", a.quiet, "print nothing; the exit code says it all");
  check->add_option("--gradescope", a.gradescope, "also write Gradescope's results.json here");
  check->add_flag("--watch", a.watch, "grade again each time a shader file is saved (Ctrl-C to stop)");
  check->add_option("--cache", a.cache_dir, "keep renders of the reference here between runs")
      ->capture_default_str();
  check->add_flag("--no-cache", a.no_cache, "render everything afresh and keep nothing");

  std::vector<std::string> verify_tasks;
  std::string samples_root = grader::runner::default_samples_root();
  std::string verify_backend = "egl";
  CLI::App* verify = app.add_subcommand(
      "verify",
      "CI for the tasks: the reference passes, and every sample submission gets its labelled verdict.");
  verify->add_option("TASK", verify_tasks, "tasks to verify (default: all)");
  verify->add_option("--samples", samples_root, "folder of sample submissions, one sub-folder per task");
  verify->add_option("--backend", verify_backend, "egl (default), egl-device or osmesa");
  std::string junit_path;
  verify->add_option("--junit", junit_path, "also write the results as JUnit XML to this file");
  std::string verify_cache = grader::default_cache_dir();
  bool verify_no_cache = false;
  verify->add_option("--cache", verify_cache, "keep renders of the reference and the mistakes here")
      ->capture_default_str();
  verify->add_flag("--no-cache", verify_no_cache, "render everything afresh and keep nothing");
  std::vector<std::string> verify_scenes;
  verify
      ->add_option("--scenes", verify_scenes,
                   "only these scenes (or scene/light setups), comma-separated: a correct formulation must "
                   "pass them, a mistake they do not show may")
      ->delimiter(',');

  GradeArgs g;
  CLI::App* grade = app.add_subcommand("grade", "Grade a whole class: one sub-folder per student.");
  grade->add_option("TASK", g.task, "task folder, or the name of one under tasks/")->required();
  grade->add_option("SUBMISSIONS_ROOT", g.root, "folder with one sub-folder per student")->required();
  grade->add_option("--out", g.out_dir, "reports go to DIR/<student>/report.json; the summary beside them")
      ->required();
  grade->add_option("--workers", g.workers, "worker processes (default: the number of cores)")
      ->check(CLI::Range(0, 256));
  grade
      ->add_option(
          "--timeout", g.timeout,
          "seconds per submission, from when its worker is ready, before it is stopped (verdict timeout)")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  grade
      ->add_option("--memory-mb", g.memory_mb,
                   "address-space limit per worker, MiB; 0: no limit (verdict crash when reached)")
      ->check(CLI::Range(0, 1 << 20))
      ->capture_default_str();
  grade->add_option("--shard", g.shard, "K/N: grade every N-th student starting at K (for many machines)");
  grade->add_option("--backend", g.backend, "egl (default), egl-device or osmesa");
  grade->add_option("--junit", g.junit, "also write one JUnit test case per student to this file");
  grade->add_flag("--gradescope", g.gradescope, "also write Gradescope's results.json beside each report");
  grade->add_flag("--no-html", g.no_html, "write no report.html and no pictures (faster)");
  grade->add_option("--cache", g.cache_dir, "keep renders of the reference here")->capture_default_str();
  grade->add_flag("--no-cache", g.no_cache, "render everything afresh and keep nothing");

  std::string merge_dir;
  CLI::App* merge = app.add_subcommand("merge", "Build the class summary from the reports of every shard.");
  merge->add_option("DIR", merge_dir, "the --out folder the shards wrote into")->required();

  grader::bench::BenchOptions bench_options;
  bench_options.samples_root = grader::runner::default_samples_root();
  std::string bench_json;
  CLI::App* bench = app.add_subcommand(
      "bench", "Speed against error: stage times, check latency, bulk throughput, baselines and sweeps.");
  bench->add_option("TASK", bench_options.tasks, "tasks to measure (default: all)");
  bench->add_option("--task", bench_options.tasks, "a task to measure (may repeat)");
  bench->add_flag("--quick", bench_options.quick, "a few repetitions only (for tests)");
  bench->add_option("--json", bench_json, "write the results as JSON here ('-': standard output)");
  bench->add_option("--samples", bench_options.samples_root,
                    "folder of sample submissions, one sub-folder per task");
  bench->add_option("--workers", bench_options.workers, "bulk workers (default: the number of cores)");
  bench->add_option("--submissions", bench_options.bulk_submissions,
                    "bulk: at least this many (default 200)");
  bench->add_option("--runs", bench_options.latency_runs, "`grader check` runs timed (default 5)");
  bench->add_option("--naive-renders", bench_options.naive_renders,
                    "fresh-process renders timed (default 8)");
  std::string sweep_axes, sweep_resolutions, sweep_backends, sweep_threads;
  bench->add_option("--sweep", sweep_axes,
                    "axes, comma-separated: resolution, scenes, backend, threads, all");
  bench->add_option("--resolutions", sweep_resolutions, "sweep: sizes (default 32,64,256 and the task's)");
  bench->add_option("--backends", sweep_backends, "sweep: egl, osmesa, softpipe (default all three)");
  bench->add_option("--threads", sweep_threads, "sweep: LP_NUM_THREADS values (default 1,2)");
  bench->add_flag("--sweep-only", bench_options.sweep_only, "only the sweeps");

  // The naive harness's unit of work: one render in a fresh process (hidden).
  std::string render_task, render_folder, render_setup, render_pass, render_out;
  int render_resolution = 0;
  CLI::App* bench_render = app.add_subcommand("bench-render", "")->group("");
  bench_render->add_option("TASK", render_task)->required();
  bench_render->add_option("SUBMISSION", render_folder)->required();
  bench_render->add_option("SETUP", render_setup)->required();
  bench_render->add_option("PASS", render_pass)->required();
  bench_render->add_option("--resolution", render_resolution);
  bench_render->add_option("--out", render_out)->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kGraderError;
  }
  if (check->parsed()) return run_check(a);
  if (grade->parsed()) return run_grade(g);
  if (merge->parsed()) return run_merge(merge_dir);
  if (bench->parsed()) {
    if (std::string problem = grader::bench::parse_lists(bench_options, sweep_axes, sweep_resolutions,
                                                         sweep_backends, sweep_threads);
        !problem.empty())
      return grader_error(problem);
    if (std::string problem = grader::bench::validate(bench_options); !problem.empty())
      return grader_error(problem);
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    bench_options.grader_binary = n > 0 ? std::string(self, static_cast<std::size_t>(n)) : argv[0];
    std::ostream& text = bench_json == "-" ? std::cerr : std::cout;
    auto result = grader::bench::run(bench_options, text);
    if (!result) return grader_error(result.error());
    const std::string dumped = result->dump(2) + "\n";
    if (bench_json == "-")
      std::cout << dumped << std::flush;
    else if (!bench_json.empty())
      if (std::string e = grader::report::write_file_atomically(bench_json, dumped); !e.empty())
        return grader_error(e);
    return kPass;
  }
  if (bench_render->parsed())
    return grader::bench::render_one(render_task, render_folder, render_setup, render_pass, render_resolution,
                                     render_out);
  if (verify->parsed())
    return run_verify(verify_tasks, samples_root, verify_backend, junit_path,
                      verify_no_cache ? "" : verify_cache, isatty(STDOUT_FILENO) != 0, verify_scenes);
  return kGraderError;
}

// Every error a person can cause comes back as a value; should a library throw all the same,
// the grader says so and exits 2 instead of aborting.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& error) {
    return grader_error(std::string("internal error: ") + error.what() +
                        " (please report it, with the command)");
  } catch (...) {
    return grader_error("internal error (please report it, with the command)");
  }
}
