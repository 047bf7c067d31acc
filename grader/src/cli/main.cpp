// The command-line tool: argument parsing and exit codes only (docs/report.md sections 1 and 2).
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "checks/samples.h"
#include "classroom/bulk.h"
#include "classroom/merge.h"
#include "console/check.h"
#include "console/grade.h"
#include "console/init.h"
#include "console/verify.h"
#include "core/edit_distance.h"
#include "core/input_file.h"
#include "core/install_paths.h"
#include "grader/grader.h"
#include "report/outputs.h"
#include "report/junit.h"
#include "report/summary.h"
#include "session/isolate.h"
#include "session/unfinished.h"
#include "session/watch.h"
#include "spec/task.h"
#ifdef GRADER_HAVE_SERVE
#include "serve/command.h"
#include "serve/worker.h"
#endif

namespace {

namespace fs = std::filesystem;
using grader::runner::IsolationResult;

constexpr int kPass = 0, kFail = 1, kGraderError = 2;

int grader_error(const std::string& message) {
  std::cerr << "grader: " << message << "\n";
  return kGraderError;
}
int grader_error(const grader::Problem& problem) { return grader_error(grader::format_problem(problem)); }

// Every output-file option takes "-" for standard output.
using grader::report::write_output;

// While an output goes to standard output ("-"), what the command prints for people goes to
// standard error instead, so that the output stays whole.
class PeopleToStderr {
 public:
  explicit PeopleToStderr(bool active) : saved_(active ? std::cout.rdbuf(std::cerr.rdbuf()) : nullptr) {}
  ~PeopleToStderr() { restore(); }
  void restore() {
    if (saved_ != nullptr) std::cout.rdbuf(saved_);
    saved_ = nullptr;
  }
  PeopleToStderr(const PeopleToStderr&) = delete;
  PeopleToStderr& operator=(const PeopleToStderr&) = delete;

 private:
  std::streambuf* saved_;
};

// Colour for people: --color=auto (a terminal, and NO_COLOR not set), always or never.
std::string g_color = "auto";
bool use_colour(int fd) {
  if (g_color == "always") return true;
  if (g_color == "never") return false;
  const char* no_color = std::getenv("NO_COLOR");
  if (no_color != nullptr && *no_color != '\0') return false;
  return isatty(fd) != 0;
}

// How many times Ctrl-C (or SIGTERM) came: `grade` finishes what is in flight after the first
// and stops at once after the second.
volatile int g_stop = 0;
volatile int g_signal = 0;  // the last signal that came
extern "C" void on_interrupt(int signal) {
  g_stop = g_stop + 1;
  g_signal = signal;
}

#ifdef GRADER_HAVE_SERVE
CLI::App* add_serve(CLI::App& app, grader::serve::ServeCommand& s, int& memory_mb, int& max_upload_kb,
                    bool& no_cache, bool& no_sandbox) {
  CLI::App* serve = app.add_subcommand(
      "serve", "Serve a page and an API where students check their shaders from a browser (docs/serve.md).");
  serve->add_option("TASK", s.tasks, "tasks to offer, folders or names under tasks/ (default: all)");
  serve->add_option("--host", s.server.host, "address to listen on (default: loopback only)")->capture_default_str();
  serve->add_option("--port", s.server.port, "port to listen on; 0: any free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  serve->add_option("--workers", s.workers, "worker processes that grade (default: the number of cores)")
      ->check(CLI::Range(0, 256));
  serve->add_option("--timeout", s.timeout, "seconds per check before it is stopped (verdict timeout)")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  serve->add_option("--memory-mb", memory_mb, "address-space limit per worker, MiB; 0: no limit")
      ->check(CLI::Range(0, 1 << 20))
      ->capture_default_str();
  serve->add_option("--queue", s.queue, "checks waiting for a worker, at most (then 503)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  serve->add_option("--max-upload-kb", max_upload_kb, "a check's whole request, KiB, at most (then 413)")
      ->check(CLI::Range(16, 1 << 20))
      ->capture_default_str();
  serve->add_option("--rate", s.server.rate_per_minute, "checks per minute per client address; 0: no limit")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  serve->add_option("--burst", s.server.burst, "checks a client may send at once before --rate applies")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  serve->add_option("--request-timeout", s.server.request_seconds, "seconds a request's upload may take (then 408)")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  serve->add_option("--idle-timeout", s.server.idle_seconds, "seconds a connection may send nothing")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  serve->add_option("--connections", s.server.connections, "connections open at once, at most")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  serve->add_option("--connections-per-client", s.server.connections_per_client,
                    "connections one client address may hold open")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  serve->add_option("--token-file", s.token_file, "a file whose first line is the course password the API asks for");
  serve->add_option("--keep", s.server.keep_dir, "keep each check's files and report in a folder of its own here");
  serve->add_flag("--trust-proxy", s.server.forwarded,
                  "the client is the last address of X-Forwarded-For (behind a reverse proxy only)");
  serve->add_option("--backend", s.backend, "egl (default), egl-device or osmesa");
  serve->add_option("--cache", s.cache_dir, "keep renders of the reference here")->capture_default_str();
  serve->add_flag("--no-cache", no_cache, "render everything afresh and keep nothing");
  serve->add_flag("--no-sandbox", no_sandbox, "no syscall filter in the workers (for debugging only)");
  return serve;
}
#endif

struct CheckArgs {
  std::string task, folder, vertex, fragment, backend = "egl";
  // Where the report goes (--json, --out, --gradescope, --prairielearn, --quiet), and where the
  // pictures are written: --out, or for --prairielearn alone a temporary folder.
  grader::console::CheckOutputs out;
  bool watch = false, exr = false;
  int resolution = 0;
  double timeout = 60;
  int memory_mb = static_cast<int>(grader::kDefaultMemoryBytes >> 20);
  std::string cache_dir = grader::default_cache_dir();
  bool no_cache = false;
};

// Writes the report where it was asked for and prints the summary; returns the exit code.
int deliver(const grader::Report& report, const CheckArgs& a,
            const std::map<std::string, std::string>& paths = {}) {
  grader::console::CheckOutputs outputs = a.out;
  outputs.colour = use_colour(STDOUT_FILENO);
  outputs.paths = paths;
  if (auto delivered = grader::console::deliver(report, outputs, std::cout); !delivered)
    return grader_error(delivered.error());
  return report.verdict == grader::Verdict::pass ? kPass : kFail;
}

// One grading of `check`, in whichever process runs it; returns the exit code.
using CheckWork = std::function<int(const std::function<void()>& ready)>;

// Why a grading child that did not exit on its own ended.
grader::runner::Unfinished unfinished_why(const IsolationResult& ended) {
  if (ended.ending == IsolationResult::Ending::timed_out) return grader::runner::Unfinished::timed_out;
  return ended.out_of_memory ? grader::runner::Unfinished::out_of_memory
                             : grader::runner::Unfinished::crashed;
}

// The submission `check` was given: a folder, or both shader files; or what is wrong with them.
grader::Result<grader::Submission> submission_of(const CheckArgs& a, const grader::spec::Task& task) {
  grader::Submission submission;
  if (!a.folder.empty()) {
    if (!a.vertex.empty() || !a.fragment.empty())
      return grader::fail("give either a SUBMISSION folder or --vert and --frag, not both");
    std::error_code ec;
    if (!fs::is_directory(a.folder, ec)) {
      const std::string kind = grader::not_a_regular_file(a.folder);
      if (kind.empty())  // a file: the usual slip is to give one of the shaders
        return grader::fail("'" + a.folder + "' is a file; give the folder that holds " + task.vertex_file +
                            " and " + task.fragment_file + ", or give the files with --vert and --frag");
      return grader::fail("the submission folder '" + a.folder + "' " + kind);
    }
    submission.folder = a.folder;
    return submission;
  }
  if (a.vertex.empty() || a.fragment.empty())
    return grader::fail("give a SUBMISSION folder, or both --vert FILE and --frag FILE");
  submission.vertex_path = a.vertex;
  submission.fragment_path = a.fragment;
  return submission;
}

// `check --watch`: grades in a child process again each time a shader file is saved, until Ctrl-C.
int watch_check(const CheckArgs& a, const grader::spec::Task& task, const grader::Submission& submission,
                const CheckWork& work, std::size_t memory) {
  const std::vector<std::string> files = {
      submission.folder.empty() ? a.vertex : (fs::path(submission.folder) / task.vertex_file).string(),
      submission.folder.empty() ? a.fragment : (fs::path(submission.folder) / task.fragment_file).string()};
  std::signal(SIGINT, on_interrupt);
  auto grade = [&] {
    const IsolationResult ended = grader::runner::run_isolated(work, {a.timeout, memory});
    if (ended.ending == IsolationResult::Ending::slow_start ||
        ended.ending == IsolationResult::Ending::not_started)
      grader_error(ended.message);
    else if (ended.ending != IsolationResult::Ending::exited)
      deliver(
          grader::runner::unfinished_report(task, a.folder, unfinished_why(ended), a.timeout, ended.message),
          a);
    std::cout << "watching " << files[0] << " and " << files[1] << " (Ctrl-C to stop)\n" << std::flush;
  };
  grader::runner::watch_files(files, grade, &g_stop);
  return kPass;
}

// The exit code of a `check` graded in a child process: the child's, or that of the report of
// why it did not finish.
int isolated_check(const CheckArgs& a, const grader::spec::Task& task, const grader::Submission& submission,
                   const CheckWork& work, std::size_t memory) {
  // The process ends right after: it does not wait for the child's own ending once the report is out.
  const IsolationResult ended = grader::runner::run_isolated(work, {a.timeout, memory, false});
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
      grader::runner::unfinished_report(task, shown, unfinished_why(ended), a.timeout, ended.message), a);
}

int run_check(const CheckArgs& given) {
  CheckArgs a = given;
  a.out.images_dir = a.out.out_dir;
  // PrairieLearn's pictures need the images even when no --out folder is asked for.
  struct Scratch {
    std::string dir;
    ~Scratch() {
      std::error_code ec;
      if (!dir.empty()) fs::remove_all(dir, ec);
    }
  } scratch;
  if (!a.out.prairielearn.empty() && a.out.out_dir.empty()) {
    std::string pattern = (fs::temp_directory_path() / "grader-pictures-XXXXXX").string();
    if (::mkdtemp(pattern.data()) != nullptr) scratch.dir = a.out.images_dir = pattern;
  }
  auto task = grader::load_task(a.task);
  if (!task) return grader_error(task.error());
  auto backend = grader::engine::parse_backend(a.backend);
  if (!backend) return grader_error(backend.error());
  const grader::Result<grader::Submission> given_submission = submission_of(a, *task);
  if (!given_submission) return grader_error(given_submission.error());
  const grader::Submission& submission = *given_submission;
  grader::CheckOptions options;
  options.backend = *backend;
  options.resolution = a.resolution;
  options.out_dir = a.out.images_dir;
  options.exr = a.exr;
  options.cache_dir = a.no_cache ? "" : a.cache_dir;
  const std::size_t memory = static_cast<std::size_t>(a.memory_mb) << 20;
  if (grader::Result<void> fits =
          grader::spec::check_memory(*task, a.resolution > 0 ? a.resolution : task->resolution, memory);
      !fits)
    return grader_error(fits.error().message + (a.resolution > 0
                                                    ? " (lower --resolution, or raise --memory-mb)"
                                                    : " (raise --memory-mb, or give 0 for no limit)"));
  const CheckWork work = [&](const std::function<void()>& ready) -> int {
    auto report = grader::check(*task, submission, options, ready, [](const std::string& warning) {
      std::cerr << "grader: warning: " << warning << "\n";
    });
    if (!report)
      return grader_error(grader::runner::with_memory_hint(grader::format_problem(report.error()), memory));
    // Compile errors name the files as the user gave them, so an editor can jump there: the
    // report names them inside the submission folder.
    std::map<std::string, std::string> paths;
    if (submission.folder.empty()) {
      paths[fs::path(a.vertex).filename().string()] = a.vertex;
      paths[fs::path(a.fragment).filename().string()] = a.fragment;
    } else {
      for (const grader::Diagnostic& d : report->diagnostics)
        if (!d.where.file.empty()) paths[d.where.file] = (fs::path(a.folder) / d.where.file).string();
    }
    return deliver(*report, a, paths);
  };
  if (a.watch) return watch_check(a, *task, submission, work, memory);
  if (a.timeout <= 0 && a.memory_mb == 0) return work({});
  // The grading runs in a child process: an endless loop, a crash or running out of memory ends
  // only the child.
  return isolated_check(a, *task, submission, work, memory);
}

struct VerifyArgs {
  std::vector<std::string> tasks;
  std::string samples_root = grader::runner::default_samples_root();
  std::string backend = "egl", junit_path;
  std::string cache_dir = grader::default_cache_dir();
  bool no_cache = false;
  bool mutants = false;
  std::vector<std::string> scenes;
};

int run_verify(const VerifyArgs& v, bool colour) {
  PeopleToStderr people(v.junit_path == "-");
  auto backend = grader::engine::parse_backend(v.backend);
  if (!backend) return grader_error(backend.error());
  grader::console::VerifyRequest request;
  request.tasks = v.tasks;
  request.samples_root = v.samples_root;
  request.options.backend = *backend;
  request.options.cache_dir = v.no_cache ? "" : v.cache_dir;
  request.mutants = v.mutants;
  request.scenes = v.scenes;
  request.colour = colour;
  auto totals = grader::console::verify(request, std::cout);
  if (!totals) return grader_error(totals.error());
  people.restore();
  if (!v.junit_path.empty())
    if (auto written = write_output(v.junit_path, grader::report::junit_xml(totals->junit)); !written)
      return grader_error(written.error());
  return totals->failed == 0 ? kPass : kFail;
}

// `grader merge DIR`: the class summary from every report under DIR.
int run_merge(const std::string& dir) {
  auto merged = grader::runner::merge_reports(dir);
  if (!merged) return grader_error(merged.error());
  std::cout << *merged << " reports: summary.json, summary.csv and index.html in " << dir << "\n";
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
  const auto shard = grader::runner::parse_shard(a.shard);
  if (!shard) return grader_error(shard.error());
  options.shard_index = shard->index;
  options.shard_count = shard->count;
  auto task = grader::load_task(a.task);
  if (!task) return grader_error(task.error());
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
  if (grader::Result<void> fits = grader::spec::check_memory(*task, task->resolution, options.memory_bytes);
      !fits)
    return grader_error(fits.error().message + " (raise --memory-mb, or give 0 for no limit)");
  // A task whose reference disagrees with its own model grades the class against a wrong picture.
  if (grader::Result<std::string> warning = grader::reference_warning(*task, options.check); !warning)
    return grader_error(warning.error());
  else if (!warning->empty())
    std::cerr << "grader: warning: " << *warning << "\n";
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const bool tty = isatty(STDERR_FILENO) != 0;
  auto results =
      grader::runner::grade_class(*task, a.root, options, grader::console::progress_printer(tty, std::cerr), &g_stop);
  if (tty) std::cerr << "\n";
  if (!results) {
    // Stopped by Ctrl-C or SIGTERM: the shell's convention, 128 + the signal (130 for Ctrl-C),
    // so that a script tells an interruption from a failure of the grader.
    if (g_stop > 0) {
      std::cerr << "grader: " << grader::format_problem(results.error()) << "\n";
      return 128 + g_signal;
    }
    return grader_error(results.error());
  }
  const std::vector<grader::report::StudentRow> rows = grader::runner::summary_rows(*results, a.out_dir);
  std::string suffix;  // summary.<K>.json of shard K
  if (options.shard_count > 1) {
    suffix = ".";
    suffix += std::to_string(options.shard_index);
  }
  if (auto written = grader::runner::write_class_summary(a.out_dir, suffix, *task, rows, options.shard_index,
                                                         options.shard_count);
      !written)
    return grader_error(written.error());
  if (!a.junit.empty())
    if (auto written = write_output(
            a.junit, grader::report::junit_xml(grader::runner::student_cases(task->name, *results)));
        !written)
      return grader_error(written.error());
  PeopleToStderr people(a.junit == "-");
  grader::console::print_grade_totals(rows, suffix, a.out_dir, std::cout);
  return kPass;
}

CLI::App* add_check(CLI::App& app, CheckArgs& a) {
  CLI::App* check = app.add_subcommand("check", "Grade one submission.");
  check->add_option("TASK", a.task, "task folder, or the name of one under tasks/")->required();
  check->add_option("SUBMISSION", a.folder, "folder holding the shader files the task names");
  check->add_option("--vert", a.vertex, "the vertex shader file");
  check->add_option("--frag", a.fragment, "the fragment shader file");
  check->add_option("--json", a.out.json, "write the JSON report here ('-': standard output)");
  check->add_option("--out", a.out.out_dir,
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
  check->add_flag("--quiet", a.out.quiet, "print nothing; the exit code says it all");
  check->add_option("--gradescope", a.out.gradescope, "also write Gradescope's results.json here");
  check->add_option("--prairielearn", a.out.prairielearn,
                    "also write PrairieLearn's results.json here (score 0 to 1, tests, pictures)");
  check->add_flag("--watch", a.watch, "grade again each time a shader file is saved (Ctrl-C to stop)");
  check->add_option("--cache", a.cache_dir, "keep renders of the reference here between runs")
      ->capture_default_str();
  check->add_flag("--no-cache", a.no_cache, "render everything afresh and keep nothing");
  return check;
}

CLI::App* add_verify(CLI::App& app, VerifyArgs& v) {
  CLI::App* verify = app.add_subcommand(
      "verify",
      "CI for the tasks: the reference passes, and every sample submission gets its labelled verdict.");
  verify->add_option("TASK", v.tasks, "tasks to verify (default: all)");
  verify->add_option("--samples", v.samples_root, "folder of sample submissions, one sub-folder per task");
  verify->add_option("--backend", v.backend, "egl (default), egl-device or osmesa");
  verify->add_option("--junit", v.junit_path, "also write the results as JUnit XML to this file");
  verify->add_option("--cache", v.cache_dir, "keep renders of the reference and the mistakes here")
      ->capture_default_str();
  verify->add_flag("--no-cache", v.no_cache, "render everything afresh and keep nothing");
  verify->add_flag(
      "--mutants", v.mutants,
      "also grade the reference's mutants (grader mutate): figures per operator; a blind spot fails");
  verify
      ->add_option("--scenes", v.scenes,
                   "only these scenes (or scene/light setups), comma-separated: a correct formulation must "
                   "pass them, a mistake they do not show may")
      ->delimiter(',');
  return verify;
}

struct MutateArgs {
  std::vector<std::string> tasks;
  std::string backend = "egl", json_path, library_dir;
  std::string cache_dir = grader::default_cache_dir();
  bool no_cache = false;
  int workers = 0;
};

CLI::App* add_mutate(CLI::App& app, MutateArgs& m) {
  CLI::App* mutate = app.add_subcommand(
      "mutate", "Mutation testing: grade one-change mutants of the reference and say which the scenes miss.");
  mutate->add_option("TASK", m.tasks, "task folders, or names of tasks under tasks/ (default: all)");
  mutate->add_option("--json", m.json_path, "also write the figures and every mutant as JSON (- for stdout)");
  mutate->add_option("--backend", m.backend, "egl (default), egl-device or osmesa");
  mutate->add_option("--library", m.library_dir,
                     "write the killed mutants no library mistake explains here, as draft mistake folders");
  mutate->add_option("--cache", m.cache_dir, "keep renders of the reference here")->capture_default_str();
  mutate->add_flag("--no-cache", m.no_cache, "render everything afresh and keep nothing");
  mutate->add_option("--workers", m.workers, "worker processes (default: the number of cores)")
      ->check(CLI::Range(1, 256));
  return mutate;
}

// `grader mutate TASK...`: a line per mutant, the figures per operator, and JSON if asked.
// Exit 1 when some mutant is a blind spot of the task's scenes.
int run_mutate(const MutateArgs& m) {
  auto backend = grader::engine::parse_backend(m.backend);
  if (!backend) return grader_error(backend.error());
  grader::console::MutateRequest request;
  request.tasks = m.tasks;
  request.options.check.backend = *backend;
  request.options.check.cache_dir = m.no_cache ? "" : m.cache_dir;
  request.options.workers = m.workers;
  request.library_dir = m.library_dir;
  auto totals = grader::console::mutate(request, m.json_path == "-" ? std::cerr : std::cout);
  if (!totals) return grader_error(totals.error());
  if (!m.json_path.empty())
    if (auto written = write_output(m.json_path, totals->tasks.dump(2) + "\n"); !written)
      return grader_error(written.error());
  return totals->blind_spots ? kFail : kPass;
}

struct InitArgs {
  std::string vertex, fragment, out_dir, name, backend = "egl";
};

CLI::App* add_init(CLI::App& app, InitArgs& i) {
  CLI::App* init = app.add_subcommand(
      "init", "Write a task folder from reference shaders: roles guessed, the lighting model fitted, verified.");
  init->add_option("--vert", i.vertex, "the reference's vertex shader")->required();
  init->add_option("--frag", i.fragment, "the reference's fragment shader")->required();
  init->add_option("--out", i.out_dir, "the task folder to write (default: one named after the task, here)");
  init->add_option("--name", i.name, "the task's name (default: the reference's folder's name)");
  init->add_option("--backend", i.backend, "egl (default), egl-device or osmesa");
  return init;
}

// `grader init --vert V --frag F`: exit 0 when the written task verifies, 1 when it was written
// but no model agrees or verify fails, 2 when nothing could be written.
int run_init(const InitArgs& i) {
  auto backend = grader::engine::parse_backend(i.backend);
  if (!backend) return grader_error(backend.error());
  grader::init::InitRequest request;
  request.vertex = i.vertex;
  request.fragment = i.fragment;
  request.out_dir = i.out_dir;
  request.name = i.name;
  request.options.backend = *backend;
  auto outcome = grader::console::init(request, std::cout);
  if (!outcome) return grader_error(outcome.error());
  return outcome->agreed && outcome->verified ? kPass : kFail;
}

CLI::App* add_grade(CLI::App& app, GradeArgs& g) {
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
  return grade;
}

struct BenchArgs {
  grader::bench::BenchOptions options;
  std::string json, sweep_axes, sweep_resolutions, sweep_backends, sweep_threads, class_sizes;
};

CLI::App* add_bench(CLI::App& app, BenchArgs& b) {
  b.options.samples_root = grader::runner::default_samples_root();
  CLI::App* bench = app.add_subcommand(
      "bench", "Speed against error: stage times, check latency, bulk throughput, baselines and sweeps.");
  bench->add_option("TASK", b.options.tasks, "tasks to measure (default: all)");
  bench->add_option("--task", b.options.tasks, "a task to measure (may repeat)");
  bench->add_flag("--quick", b.options.quick, "a few repetitions only (for tests)");
  bench->add_option("--json", b.json, "write the results as JSON here ('-': standard output)");
  bench->add_option("--samples", b.options.samples_root,
                    "folder of sample submissions, one sub-folder per task");
  bench->add_option("--workers", b.options.workers, "bulk workers (default: the number of cores)");
  bench->add_option("--submissions", b.options.bulk_submissions, "bulk: at least this many (default 200)");
  bench->add_option("--runs", b.options.latency_runs, "`grader check` runs timed (default 5)");
  bench->add_option("--naive-renders", b.options.naive_renders, "fresh-process renders timed (default 8)");
  bench->add_option("--sweep", b.sweep_axes,
                    "axes, comma-separated: resolution, scenes, backend, threads, all");
  bench->add_option("--resolutions", b.sweep_resolutions, "sweep: sizes (default 32,64,256 and the task's)");
  bench->add_option("--backends", b.sweep_backends, "sweep: egl, osmesa, softpipe (default all three)");
  bench->add_option("--threads", b.sweep_threads, "sweep: LP_NUM_THREADS values (default 1,2)");
  bench->add_flag("--sweep-only", b.options.sweep_only, "only the sweeps (and --distinct, --mutate)");
  bench->add_option("--class", b.options.class_dir,
                    "time this class (one folder a student) as `grade` grades it, beside the bare minimum and "
                    "an xargs loop of `grader check`, and name the slowest students; nothing else is run");
  bench->add_flag("--distinct", b.options.distinct,
                  "also grade a class of --submissions distinct programs (the samples made distinct), Mesa's "
                  "shader cache off, with the stage table");
  bench->add_flag("--mutate", b.options.mutate,
                  "also time `grader mutate` of each task: one worker and --workers, fresh processes");
  bench->add_option("--mutate-runs", b.options.mutate_runs,
                    "`grader mutate` runs per worker count (default 3)");
  bench->add_flag("--scaling", b.options.scaling,
                  "also time `grade` of classes of growing size (distinct programs, Mesa's shader cache off) and "
                  "fit a line to 2000 students");
  bench->add_option("--class-sizes", b.class_sizes, "--scaling: the sizes, comma-separated (default 25,50,100,200)");
  bench->add_option("--plots", b.options.plots_dir,
                    "write the curves this run measured as SVG here (--scaling: class size; --sweep: time against "
                    "error; --sweep resolution: time against resolution too)");
  return bench;
}

int run_bench(BenchArgs& b, const char* argv0) {
  if (grader::Result<void> parsed = grader::bench::parse_lists(b.options, b.sweep_axes, b.sweep_resolutions,
                                                               b.sweep_backends, b.sweep_threads, b.class_sizes);
      !parsed)
    return grader_error(parsed.error());
  if (grader::Result<void> valid = grader::bench::validate(b.options); !valid)
    return grader_error(valid.error());
  const std::filesystem::path self = grader::executable_path();
  b.options.grader_binary = self.empty() ? std::string(argv0) : self.string();
  std::ostream& text = b.json == "-" ? std::cerr : std::cout;
  auto result = grader::bench::run(b.options, text);
  if (!result) return grader_error(result.error());
  if (!b.json.empty())
    if (auto written = write_output(b.json, result->dump(2) + "\n"); !written)
      return grader_error(written.error());
  return kPass;
}

// The naive harness's unit of work: one render in a fresh process (hidden).
struct RenderArgs {
  std::string task, folder, setup, pass, out;
  int resolution = 0;
};

CLI::App* add_bench_render(CLI::App& app, RenderArgs& r) {
  CLI::App* bench_render = app.add_subcommand("bench-render", "")->group("");
  bench_render->add_option("TASK", r.task)->required();
  bench_render->add_option("SUBMISSION", r.folder)->required();
  bench_render->add_option("SETUP", r.setup)->required();
  bench_render->add_option("PASS", r.pass)->required();
  bench_render->add_option("--resolution", r.resolution);
  bench_render->add_option("--out", r.out)->required();
  return bench_render;
}

// "grader chek ...": the command is named, with the closest one when it is near.
std::optional<std::string> unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return std::nullopt;
  const std::string given = argv[1];
  std::string closest;
  std::size_t best = std::string::npos;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == given) return std::nullopt;
    if (sub->get_group().empty()) continue;  // hidden: never suggested
    const std::size_t d = grader::edit_distance(given, sub->get_name());
    if (d < best) {
      best = d;
      closest = sub->get_name();
    }
  }
  std::string message = "unknown command '" + given + "'";
  if (best <= 2) message += "; did you mean '" + closest + "'?";
  return message + " (grader --help lists the commands)";
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"Grades GLSL lighting assignments term by term."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("grader ") + GRADER_VERSION);
  app.add_option("--color", g_color,
                 "colour in the terminal: auto (default: a terminal without NO_COLOR), always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}));
  app.fallthrough();
  CheckArgs a;
  CLI::App* check = add_check(app, a);
  VerifyArgs v;
  CLI::App* verify = add_verify(app, v);
  GradeArgs g;
  CLI::App* grade = add_grade(app, g);
  MutateArgs mu;
  CLI::App* mutate = add_mutate(app, mu);
  InitArgs in;
  CLI::App* init = add_init(app, in);
  std::string merge_dir;
  CLI::App* merge = app.add_subcommand("merge", "Build the class summary from the reports of every shard.");
  merge->add_option("DIR", merge_dir, "the --out folder the shards wrote into")->required();
  BenchArgs b;
  CLI::App* bench = add_bench(app, b);
  RenderArgs r;
  CLI::App* bench_render = add_bench_render(app, r);
#ifdef GRADER_HAVE_SERVE
  grader::serve::ServeCommand sv;
  sv.cache_dir = grader::default_cache_dir();
  int serve_memory_mb = static_cast<int>(grader::kDefaultMemoryBytes >> 20);
  int serve_upload_kb = static_cast<int>(sv.server.max_request_bytes >> 10);
  bool serve_no_cache = false, serve_no_sandbox = false;
  CLI::App* serve = add_serve(app, sv, serve_memory_mb, serve_upload_kb, serve_no_cache, serve_no_sandbox);
  // The worker `serve` starts: no options of its own (they come over its pipe).
  CLI::App* serve_worker = app.add_subcommand("serve-worker", "")->group("");
#else
  app.add_subcommand("serve", "Serve a page and an API for students (not in this build)");
  // Whatever follows it, the command says why it cannot run (before its arguments are read).
  if (argc > 1 && std::string(argv[1]) == "serve")
    return grader_error("this grader was built without `serve` (a portable build, or GRADER_SERVE=OFF): build "
                        "it from source as docs/building.md says to serve students from a browser");
#endif
  if (std::optional<std::string> unknown = unknown_command(app, argc, argv)) return grader_error(*unknown);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kGraderError;
  }
  if (check->parsed()) return run_check(a);
#ifdef GRADER_HAVE_SERVE
  if (serve_worker->parsed()) return grader::serve::worker_main();
  if (serve->parsed()) {
    sv.memory_bytes = static_cast<std::size_t>(serve_memory_mb) << 20;
    sv.server.max_request_bytes = static_cast<std::size_t>(serve_upload_kb) << 10;
    if (serve_no_cache) sv.cache_dir.clear();
    sv.sandbox = !serve_no_sandbox;
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    return grader::serve::run_serve(sv, &g_stop);
  }
#endif
  if (grade->parsed()) return run_grade(g);
  if (merge->parsed()) return run_merge(merge_dir);
  if (bench->parsed()) return run_bench(b, argv[0]);
  if (bench_render->parsed())
    return grader::bench::render_one(r.task, r.folder, r.setup, r.pass, r.resolution, r.out);
  if (verify->parsed()) return run_verify(v, use_colour(v.junit_path == "-" ? STDERR_FILENO : STDOUT_FILENO));
  if (mutate->parsed()) return run_mutate(mu);
  if (init->parsed()) return run_init(in);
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
