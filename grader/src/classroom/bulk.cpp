// The class's books for `grade` (bulk.h): which students, which shard, what an earlier run left
// (resume), each report written and read back, while classroom/worker_pool.cpp runs the
// processes. One thing: the class's side of a run.
#include "classroom/bulk.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <optional>
#include <regex>
#include <sstream>
#include <string_view>
#include <thread>

#include <nlohmann/json.hpp>

#include "classroom/image_writer.h"
#include "classroom/worker_pool.h"
#include "report/json.h"
#include "report/names.h"
#include "report/outputs.h"
#include "session/render_cache.h"
#include "session/session.h"
#include "session/submission_files.h"
#include "session/task_digest.h"
#include "session/unfinished.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

std::string report_path(const std::string& out_dir, const std::string& student) {
  return (fs::path(out_dir) / student / "report.json").string();
}

// What a report was made from, written into it as "inputs" so that a later run can tell whether
// it still holds: the task spec and the student's files.
struct Inputs {
  std::string task, submission;
};

// The two shader files as grading reads them (read_shader_file: no link followed out of the
// folder, so nothing outside it reaches the digest), or what is wrong with them.
std::string submission_digest(const spec::Task& task, const std::string& folder) {
  CacheKey digest;
  // Found and read as the session finds and reads them (read_folder_file).
  for (const std::vector<std::string>* names : {&task.vertex_names, &task.fragment_names}) {
    auto file = read_folder_file(folder, *names, "");
    digest.add(std::string(file ? "file" : "problem"));
    digest.add(file ? file->text : file.error().diagnostic.message);
  }
  return digest.hex();
}

// The same digest of what a report was made from: the files as the session read them (the
// report's sources), or the problem it had reading each. A folder that changed between the
// coordinator's look and the worker's read (a sync tool, an instructor moving files) then gets
// a report whose inputs say what the worker saw, and the next run grades it again.
std::string submission_digest(const spec::Task& task, const Report& report) {
  CacheKey digest;
  // A file found below the folder is named by its path there ("hw3/phong_frag.glsl").
  const auto is = [](const std::string& shown, const std::string& name) {
    return shown == name || (shown.size() > name.size() && shown.ends_with("/" + name));
  };
  // Any of the names the task takes for a stage; a problem is named by the first.
  for (const std::vector<std::string>* names : {&task.vertex_names, &task.fragment_names}) {
    const std::string& name = names->front();
    const auto source = std::find_if(report.sources.begin(), report.sources.end(), [&](const SourceFile& s) {
      return std::any_of(names->begin(), names->end(), [&](const std::string& n) { return is(s.name, n); });
    });
    if (source != report.sources.end()) {
      digest.add(std::string("file"));
      digest.add(source->text);
      continue;
    }
    const auto problem = std::find_if(report.diagnostics.begin(), report.diagnostics.end(),
                                      [&](const Diagnostic& d) { return is(d.where.file, name); });
    digest.add(std::string("problem"));
    digest.add(problem != report.diagnostics.end() ? problem->message : std::string("not read"));
  }
  return digest.hex();
}

// The report, and beside it report.html and Gradescope's results.json when asked for
// (report::write_outputs: the JSON report last, so its presence means the student is done).
Result<void> write_report(const GradeOptions& options, const std::string& student, const Report& report,
                          const Inputs& inputs) {
  const fs::path folder = fs::path(options.out_dir) / student;
  report::OutputFiles files;
  if (options.html) files.html = (folder / "report.html").string();
  if (options.gradescope) files.gradescope = (folder / "results.json").string();
  files.json = {report_path(options.out_dir, student)};
  files.inputs = {{"task", inputs.task}, {"submission", inputs.submission}};
  return report::write_outputs(report, files);
}

// What a run that was killed left of the files it was writing for a student it had not
// finished (every file is written to a ".tmp<pid>" name and renamed, report::write_atomically).
void remove_temporaries(const std::string& folder) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(folder, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec) && it->path().filename().string().find(".tmp") != std::string::npos)
      stale.push_back(it->path());
  for (const fs::path& path : stale) fs::remove(path, ec);
}

#if defined(GRADER_TEST_HOOKS)
// For the tests of isolation: GRADER_FAULT_INJECTION="segv:NAME" (or abort:, hang:, oom:) makes
// the worker crash, abort, hang or take all memory when it reaches the student NAME, as a driver
// might.
// Returns true for "vanish": the student's folder has been moved to "<folder>.away" for the
// worker's read (as a sync tool or an instructor moving files might), and the worker puts it
// back once the submission is graded.
bool inject_fault(const std::string& student, const std::string& folder) {
  const char* spec = std::getenv("GRADER_FAULT_INJECTION");
  if (spec == nullptr) return false;
  // A comma-separated list of kind:student.
  std::string kind;
  std::stringstream list(spec);
  for (std::string item; std::getline(list, item, ',');) {
    const auto colon = item.find(':');
    if (colon != std::string::npos && item.substr(colon + 1) == student) kind = item.substr(0, colon);
  }
  if (kind == "vanish") {
    std::error_code ec;
    fs::rename(folder, folder + ".away", ec);
    return !ec;
  }
  if (kind == "segv") raise(SIGSEGV);
  if (kind == "abort") std::abort();
  if (kind == "hang")
    for (;;) pause();
  if (kind == "oom") {  // take memory until there is none: the worker's limit must stop it
    // The limit is on address space (RLIMIT_AS), so reserving is enough to reach it. Touching
    // every page as well made this take longer than the time limit on machines where a page
    // fault is slow (sandboxed CI), and the test saw a timeout instead of the crash it injects.
    std::vector<std::unique_ptr<char[]>> hoard;
    for (;;) {
      hoard.emplace_back(new char[64 << 20]);
      hoard.back()[0] = 1;
    }
  }
  return false;
}

// For the test of the time limit: GRADER_FAULT_INJECTION="slow-start:SECONDS" makes every
// worker take that much longer to start, as a cold driver or a loaded machine might.
void inject_slow_start() {
  if (const char* spec = std::getenv("GRADER_FAULT_INJECTION"); spec != nullptr) {
    const std::string faults = spec;
    if (const auto at = faults.find("slow-start:"); at != std::string::npos)
      std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(faults.c_str() + at + 11)));
  }
}
#else
// A build without the test hooks (GRADER_TEST_HOOKS) injects no fault.
bool inject_fault(const std::string&, const std::string&) { return false; }
void inject_slow_start() {}
#endif

// The books of one grade_class run: the class, what each report is made from, the results and
// the progress told so far.
class ClassRun {
 public:
  ClassRun(const spec::Task& task, const std::string& root, const GradeOptions& options,
           const std::function<void(const GradeProgress&)>& progress, std::vector<std::string> students)
      : task_(task),
        root_(root),
        options_(options),
        progress_(progress),
        students_(std::move(students)),
        results_(students_.size()) {
    state_.event = GradeProgress::Event::resumed;
    state_.total = students_.size();
  }

  Result<std::vector<std::size_t>> resume();
  Result<void> start(const std::vector<std::size_t>& todo);
  std::vector<std::size_t> write_linked(const std::vector<std::size_t>& todo);
  Result<void> grade(const std::vector<std::size_t>& todo, const volatile int* stop_requested);
  std::vector<StudentResult>& results() { return results_; }

 private:
  // Where the files of student `index` are written.
  std::string out_folder(std::size_t index) const {
    return (fs::path(options_.out_dir) / students_[index]).string();
  }
  void not_written(std::size_t index, const std::string& error);
  void finish(std::size_t index);
  void write_and_finish(std::size_t index, const Report& report);
  void take(const WorkerPool::Outcome& outcome);
  void stopping(std::size_t in_flight);
  WorkerPool::Open worker_body(const ImageWriter* writer, bool parallel_judging) const;
  Result<void> grade_in_worker(Session& session, std::size_t index) const;

  const spec::Task& task_;
  const std::string& root_;
  const GradeOptions& options_;
  const std::function<void(const GradeProgress&)>& progress_;
  const std::vector<std::string> students_;  // this shard's, sorted
  std::vector<Inputs> inputs_;               // what each report is to be made from
  std::vector<bool> linked_;                 // the student's folder is a link
  std::vector<StudentResult> results_;
  GradeProgress state_;
  // The first report that could not be written (a full disk, a folder made read-only): no
  // submission is given out after it, those in flight finish, and the run ends with the
  // reason; every report written so far stays, so the same command resumes.
  std::string write_error_;
  std::size_t unwritten_ = 0;
};

// What each report is made from: a report of an earlier run counts only when it was made for
// this task, from the same task spec and the same files. Those are kept (their results read
// back and counted as done), the others counted as stale. Returns the students to grade, or
// the error when --out holds reports for another task.
Result<std::vector<std::size_t>> ClassRun::resume() {
  std::error_code ec;
  const std::string task_inputs = task_digest(task_);
  inputs_.resize(students_.size());
  linked_.assign(students_.size(), false);
  for (std::size_t i = 0; i < students_.size(); ++i) {
    const fs::path folder = fs::path(root_) / students_[i];
    linked_[i] = fs::is_symlink(folder, ec);
    inputs_[i] = {task_inputs, linked_[i] ? std::string("link") : submission_digest(task_, folder.string())};
  }
  std::vector<std::size_t> todo;
  std::vector<std::string> foreign;  // reports for another task
  for (std::size_t i = 0; i < students_.size(); ++i) {
    results_[i].student = students_[i];
    if (Result<StudentResult> read = read_result(report_path(options_.out_dir, students_[i]))) {
      StudentResult& prior = *read;
      prior.student = students_[i];
      if (prior.task != task_.name) {
        foreign.push_back(prior.task);
        continue;
      }
      if (prior.task_digest == inputs_[i].task && prior.submission_digest == inputs_[i].submission) {
        results_[i] = prior;
        results_[i].resumed = true;
        ++state_.done;
        continue;
      }
      ++state_.stale;
    }
    todo.push_back(i);
  }
  if (!foreign.empty())
    return fail("--out '" + options_.out_dir + "' holds reports for task '" + foreign.front() + "' (" +
                std::to_string(foreign.size()) + " of them); this run grades '" + task_.name +
                "'. Give it another --out folder, or remove those reports to grade the class again");
  return todo;
}

// Makes --out ready for the students `todo`: created, refused when it cannot be written,
// cleared of what a killed run left half written. Then tells what the resume kept.
// Returns why --out cannot be used, if it cannot.
Result<void> ClassRun::start(const std::vector<std::size_t>& todo) {
  std::error_code ec;
  fs::create_directories(options_.out_dir, ec);
  if (ec) return fail("cannot create --out '" + options_.out_dir + "': " + ec.message());
  // An --out that cannot be written is refused before anyone is graded.
  const std::string probe = (fs::path(options_.out_dir) / ".grader-write-test").string();
  if (auto written = report::write_file_atomically(probe, std::string(4096, '\n')); !written)
    return fail("--out '" + options_.out_dir + "' cannot be written (" + format_problem(written.error()) +
                ")");
  fs::remove(probe, ec);
  for (std::size_t index : todo) remove_temporaries(out_folder(index));
  if (progress_ && (state_.done > 0 || state_.stale > 0)) progress_(state_);
  state_.event = GradeProgress::Event::graded;
  return {};
}

void ClassRun::not_written(std::size_t index, const std::string& error) {
  ++unwritten_;
  if (write_error_.empty())
    write_error_ = "the report of '" + students_[index] + "' could not be written: " + error;
}

// Student `index` has its report: its result is read back from it and the progress told.
void ClassRun::finish(std::size_t index) {
  StudentResult& r = results_[index];
  if (Result<StudentResult> read = read_result(report_path(options_.out_dir, students_[index]))) {
    read->student = r.student;
    r = std::move(*read);
  }
  ++state_.done;
  state_.last = &r;
  if (progress_) progress_(state_);
}

// A report the coordinator writes itself (a linked folder, a timeout, a crash).
void ClassRun::write_and_finish(std::size_t index, const Report& report) {
  if (auto written = write_report(options_, students_[index], report, inputs_[index]); !written)
    not_written(index, format_problem(written.error()));
  else
    finish(index);
}

// A folder that is a link is not followed: its report says so, and no worker is needed.
// Returns the students of `todo` left to grade.
std::vector<std::size_t> ClassRun::write_linked(const std::vector<std::size_t>& todo) {
  std::vector<std::size_t> to_grade;
  for (std::size_t index : todo) {
    if (!linked_[index]) {
      to_grade.push_back(index);
      continue;
    }
    write_and_finish(index, linked_folder_report(task_, students_[index]));
  }
  return to_grade;
}

// What the pool says of a submission: its worker wrote the report (or could not), or it did not
// finish and its report is written here.
void ClassRun::take(const WorkerPool::Outcome& outcome) {
  using Kind = WorkerPool::Outcome::Kind;
  if (outcome.kind == Kind::done) return finish(outcome.job);
  if (outcome.kind == Kind::not_written) return not_written(outcome.job, outcome.why);
  const Unfinished why = outcome.kind == Kind::timed_out       ? Unfinished::timed_out
                         : outcome.kind == Kind::out_of_memory ? Unfinished::out_of_memory
                                                               : Unfinished::crashed;
  Report report =
      unfinished_report(task_, students_[outcome.job], why, options_.timeout_seconds, outcome.why);
  write_and_finish(outcome.job, report);
}

// The first stop request: the submissions in flight finish, no more start.
void ClassRun::stopping(std::size_t in_flight) {
  state_.event = GradeProgress::Event::stopping;
  state_.in_flight = in_flight;
  if (progress_) progress_(state_);
  state_.event = GradeProgress::Event::graded;
}

// In a worker: grades student `index` with `session` and writes the report. Returns "" or why
// the report could not be written.
Result<void> ClassRun::grade_in_worker(Session& session, std::size_t index) const {
  const std::string folder = (fs::path(root_) / students_[index]).string();
  const bool vanished = inject_fault(students_[index], folder);
  Report report = session.check(Submission{folder, "", ""}, options_.html ? out_folder(index) : "");
  if (vanished) {
    std::error_code ec;
    fs::rename(folder + ".away", folder, ec);
  }
  report.submission = students_[index];  // not the coordinator's paths: reports are the same anywhere
  const Inputs read{inputs_[index].task, submission_digest(task_, report)};
  return write_report(options_, students_[index], report, read);
}

// What each worker runs: it sends its pictures to `writer` (when there is one), opens one
// grading session, then grades submission after submission with it.
WorkerPool::Open ClassRun::worker_body(const ImageWriter* writer, bool parallel_judging) const {
  return [this, writer, parallel_judging]() -> Result<WorkerPool::Job> {
    if (writer) writer->use();
    inject_slow_start();
    CheckOptions check_options = options_.check;
    check_options.images = CheckOptions::Images::shown;  // the pictures report.html shows, no more
    check_options.parallel_judging = check_options.parallel_judging && parallel_judging;
    auto session = Session::open(task_, check_options);
    if (!session) return std::unexpected(session.error());
    std::shared_ptr<Session> opened(std::move(*session));
    return [this, opened](std::size_t index) { return grade_in_worker(*opened, index); };
  };
}

// Grades the students `todo` in a pool of workers. Returns why grading ended early (a worker
// that could not start, a stop request, a report that could not be written), if it did.
Result<void> ClassRun::grade(const std::vector<std::size_t>& todo, const volatile int* stop_requested) {
  // One process writes every worker's pictures; without it, each worker writes its own.
  std::unique_ptr<ImageWriter> writer;
  if (options_.html && !todo.empty())
    if (auto started = ImageWriter::start()) writer = std::move(*started);
  IsolationLimits limits;
  limits.seconds = options_.timeout_seconds;
  limits.memory_bytes = options_.memory_bytes;
  // A judging thread per worker only where the workers leave a core free: with every core
  // taken it measured 3% fewer submissions a second (contention), with one to spare a check 10%
  // quicker (README, "The grader's own cost").
  const bool spare_core = WorkerPool::pool_size(options_.workers, todo.size()) < WorkerPool::cores();
  const WorkerPool pool(options_.workers, limits, worker_body(writer.get(), spare_core));
  WorkerPool::Listener listener;
  listener.outcome = [this](const WorkerPool::Outcome& outcome) { take(outcome); };
  listener.give_out = [this] { return write_error_.empty(); };
  listener.stopping = [this](std::size_t in_flight) { stopping(in_flight); };
  const WorkerPool::End end = pool.run(todo, stop_requested, listener);
  if (!end.error.empty()) return fail(end.error);
  if (end.stopped_now) {
    // Stop now: the submissions in flight get no report (the temporaries their workers were
    // writing are removed), and the next run grades them.
    writer.reset();  // it may hold pictures of those submissions
    for (std::size_t index : end.held) remove_temporaries(out_folder(index));
    return fail("stopped at once; run the same command again to grade the rest (the " +
                std::to_string(end.held.size()) + " submissions in flight too)");
  }
  if (!write_error_.empty()) {
    const std::size_t left = todo.size() - end.given_out + unwritten_;
    return fail(write_error_ +
                ". Grading stopped there, and every report written before is kept: make room (or give "
                "another --out) and run the same command again to grade the " +
                std::to_string(left) + " submission" + (left == 1 ? "" : "s") + " without a report");
  }
  return {};
}

// Refuses a class folder that does not exist, and an --out inside it (its reports would be
// taken for a student on the next run). Returns the refusal, if there is one.
Result<void> refuse_folders(const std::string& root, const GradeOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return fail("the class folder '" + root + "' does not exist");
  const fs::path class_folder = fs::weakly_canonical(root, ec),
                 out = fs::weakly_canonical(options.out_dir, ec);
  const auto [end, _] = std::mismatch(class_folder.begin(), class_folder.end(), out.begin(), out.end());
  if (end == class_folder.end())
    return fail("--out '" + options.out_dir + "' is inside the class folder '" + root +
                "'; put the reports somewhere else");
  return {};
}

// The students of this shard (options.shard_index of options.shard_count), or the refusal of
// a student folder named like one of the class's own files in --out.
Result<std::vector<std::string>> shard_students(const std::string& root, const GradeOptions& options) {
  const std::vector<std::string> all = list_students(root);
  // The class's own files in --out (summary.json, summary.csv, index.html, a shard's
  // summary.K.json): a student folder of that name would stand where they are written.
  static const std::regex reserved(R"(summary(\.[0-9]+)?\.(json|csv)|index\.html)");
  for (const std::string& name : all)
    if (std::regex_match(name, reserved))
      return fail("the class folder has a student folder named '" + name +
                  "', the name of a file grade writes for the class in --out; "
                  "rename that folder and run again");
  std::vector<std::string> students;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(options.shard_count)) == options.shard_index)
      students.push_back(all[i]);
  return students;
}

}  // namespace

std::vector<std::string> list_students(const std::string& root) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(".") || name == "__MACOSX") continue;  // not students: .git, macOS's zip
    std::error_code type_ec;
    if (entry.is_symlink(type_ec)) {
      // A link to a folder, or one that leads nowhere, stands for a student; a link to a file
      // is a stray file like any other.
      const fs::file_status target = fs::status(entry.path(), type_ec);
      if (fs::is_directory(target) || !fs::exists(target)) out.push_back(name);
      continue;
    }
    if (entry.is_directory(type_ec)) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Result<StudentResult> read_result(const std::string& path) {
  std::ifstream in(path);
  if (!in) return fail(SourceLoc{path}, "cannot be read");
  const auto not_whole = [&] { return fail(SourceLoc{path}, "is not a whole report"); };  // grade it again
  try {
    StudentResult result;
    const nlohmann::json j = nlohmann::json::parse(in);
    result.task = j.at("task").get<std::string>();
    const std::optional<Verdict> verdict = report::parse_verdict(j.at("verdict").get<std::string>());
    if (!verdict) return not_whole();
    result.verdict = *verdict;
    result.score = j.at("score").get<double>();
    result.max_score = j.at("max_score").get<double>();
    result.seconds = j.contains("timing") ? j["timing"].value("seconds", 0.0) : 0.0;
    for (const auto& [name, term] : j.at("terms").items())
      if (term.at("status") == "wrong") {
        const std::optional<spec::Term> wrong = spec::parse_term(name);
        if (!wrong) return not_whole();
        result.wrong.push_back(*wrong);
      }
    if (j.contains("scenes"))
      for (const auto& [label, scene] : j["scenes"].items())
        if (scene.contains("wrong") && !scene["wrong"].empty()) {
          const std::optional<spec::SetupName> setup = report::parse_setup_label(label);
          if (!setup) return not_whole();
          result.wrong_setups.push_back(*setup);
        }
    for (const auto& f : j.at("findings")) {
      if (f.at("severity") != "error") continue;
      // One mistake that explains two terms is two findings of one code: the student has it once.
      const FindingCode code = report::parse_code(f.at("code").get<std::string>());
      if (std::find(result.codes.begin(), result.codes.end(), code) != result.codes.end()) continue;
      result.codes.push_back(code);
      std::string text = f.value("message", "");
      if (const std::string hint = f.value("hint", ""); !hint.empty()) {
        text += " Try: ";  // piece by piece: GCC 12 -O3 warns falsely (-Wrestrict) on "..." + string
        text += hint;
      }
      result.feedback.push_back(text);
    }
    if (j.contains("diagnostics"))
      for (const auto& d : j["diagnostics"]) {
        if (d.value("severity", "") != "error") continue;
        Diagnostic diagnostic;
        diagnostic.stage = d.value("stage", "");
        diagnostic.where = SourceLoc{d.value("file", ""), d.value("line", 0), d.value("column", 0)};
        diagnostic.message = d.value("message", "");
        diagnostic.source = d.value("source", "");
        result.diagnostics.push_back(std::move(diagnostic));
      }
    if (j.contains("inputs")) {
      result.task_digest = j["inputs"].value("task", "");
      result.submission_digest = j["inputs"].value("submission", "");
    }
    return result;
  } catch (...) {
    return not_whole();
  }
}

Result<std::vector<StudentResult>> grade_class(const spec::Task& task, const std::string& root,
                                               const GradeOptions& options,
                                               const std::function<void(const GradeProgress&)>& progress,
                                               const volatile int* stop_requested) {
  if (auto refused = refuse_folders(root, options); !refused) return std::unexpected(refused.error());
  auto students = shard_students(root, options);
  if (!students) return std::unexpected(students.error());
  ClassRun run(task, root, options, progress, std::move(*students));
  const auto todo = run.resume();
  if (!todo) return std::unexpected(todo.error());
  if (auto started = run.start(*todo); !started) return std::unexpected(started.error());
  if (auto graded = run.grade(run.write_linked(*todo), stop_requested); !graded)
    return std::unexpected(graded.error());
  if (stop_requested && *stop_requested > 0)
    return fail("stopped; run the same command again to grade the rest");
  return std::move(run.results());
}

}  // namespace grader::runner
