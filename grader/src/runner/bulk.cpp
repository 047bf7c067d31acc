#include "runner/bulk.h"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <new>
#include <regex>
#include <sstream>
#include <string_view>
#include <thread>

#include <nlohmann/json.hpp>

#include "report/gradescope.h"
#include "report/html.h"
#include "report/json.h"
#include "runner/image_writer.h"
#include "runner/render_cache.h"
#include "runner/session.h"
#include "runner/submission_files.h"
#include "runner/unfinished.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Worker {
  pid_t pid = -1;
  int to_worker = -1;    // the coordinator writes student indices here
  int from_worker = -1;  // and reads them back when done
  long busy_with = -1;   // the student index, or -1 when idle
  bool ready = false;    // its session is open: the clock of its submission runs from then
  Clock::time_point spawned, started;
  std::string buffer;
};

std::string report_path(const std::string& out_dir, const std::string& student) {
  return (fs::path(out_dir) / student / "report.json").string();
}

// What a report was made from, written into it as "inputs" so that a later run can tell whether
// it still holds: the task spec and the student's files.
struct Inputs {
  std::string task, submission;
};

// Every file of the task's folder (task.toml, the mistake library), of the reference and each
// mesh file, by path relative to its folder and content.
std::string task_digest(const spec::Task& task) {
  CacheKey digest;  // the render cache's content hash
  auto add_file = [&](const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    digest.add(text.str());
  };
  auto add_tree = [&](const std::string& folder) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (auto it = fs::recursive_directory_iterator(folder, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_regular_file(ec)) files.push_back(it->path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      digest.add(file.lexically_relative(folder).string());
      add_file(file);
    }
  };
  digest.add(task.name);
  add_tree(task.folder);
  add_tree(task.reference_dir);
  for (const spec::Scene& scene : task.scenes)
    if (!scene.mesh.file.empty()) add_file(scene.mesh.file);
  return digest.hex();
}

// The two shader files as grading reads them (read_shader_file: no link followed out of the
// folder, so nothing outside it reaches the digest), or what is wrong with them.
std::string submission_digest(const spec::Task& task, const std::string& folder) {
  CacheKey digest;
  for (const std::string& name : {task.vertex_file, task.fragment_file}) {
    auto text = read_shader_file((fs::path(folder) / name).string(), name, "", folder);
    digest.add(std::string(text ? "file" : "problem"));
    digest.add(text ? *text : text.error().message);
  }
  return digest.hex();
}

// The same digest of what a report was made from: the files as the session read them (the
// report's sources), or the problem it had reading each. A folder that changed between the
// coordinator's look and the worker's read (a sync tool, an instructor moving files) then gets
// a report whose inputs say what the worker saw, and the next run grades it again.
std::string submission_digest(const spec::Task& task, const Report& report) {
  CacheKey digest;
  for (const std::string& name : {task.vertex_file, task.fragment_file}) {
    const auto source = std::find_if(report.sources.begin(), report.sources.end(),
                                     [&](const SourceFile& s) { return s.name == name; });
    if (source != report.sources.end()) {
      digest.add(std::string("file"));
      digest.add(source->text);
      continue;
    }
    const auto problem = std::find_if(report.diagnostics.begin(), report.diagnostics.end(),
                                      [&](const Diagnostic& d) { return d.file == name; });
    digest.add(std::string("problem"));
    digest.add(problem != report.diagnostics.end() ? problem->message : std::string("not read"));
  }
  return digest.hex();
}

// The report, and beside it report.html and Gradescope's results.json when asked for. The JSON
// report is written last: its presence means the student is done.
// Returns what went wrong (a file that could not be written, and why), or "" when all was
// written.
std::string write_report(const GradeOptions& options, const std::string& student, const Report& report,
                         const Inputs& inputs) {
  if (options.html)
    if (std::string error = report::write_file_atomically(
            (fs::path(options.out_dir) / student / "report.html").string(), report::submission_html(report));
        !error.empty())
      return error;
  if (options.gradescope)
    if (std::string error =
            report::write_file_atomically((fs::path(options.out_dir) / student / "results.json").string(),
                                          report::dump_json(report::gradescope_results(report)));
        !error.empty())
      return error;
  nlohmann::json json = report::to_json(report);
  json["inputs"] = {{"task", inputs.task}, {"submission", inputs.submission}};
  return report::write_file_atomically(report_path(options.out_dir, student), report::dump_json(json));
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

// The worker: one session, then submission after submission until its pipe closes. It says
// "R" when its session is open, "D<index>" (or "W<index>" when the report could not be written)
// after each submission, and "E<message>" when it cannot open a session.
[[noreturn]] void worker_main(const spec::Task& task, const std::string& root,
                              const std::vector<std::string>& students, const std::vector<Inputs>& inputs,
                              const GradeOptions& options, int in, int out) {
  signal(SIGINT, SIG_IGN);  // the coordinator decides when to stop
  signal(SIGTERM, SIG_DFL);
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // and a coordinator killed with -9 takes its workers along
  if (getppid() == 1) _exit(0);
  limit_memory(options.memory_bytes);
  // For the test of the time limit: GRADER_FAULT_INJECTION="slow-start:SECONDS" makes every
  // worker take that much longer to start, as a cold driver or a loaded machine might.
  if (const char* spec = std::getenv("GRADER_FAULT_INJECTION"); spec != nullptr) {
    const std::string faults = spec;
    if (const auto at = faults.find("slow-start:"); at != std::string::npos)
      std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(faults.c_str() + at + 11)));
  }
  CheckOptions check_options = options.check;
  check_options.images = CheckOptions::Images::shown;  // the pictures report.html shows, no more
  auto session = Session::open(task, check_options);
  auto say = [&](const std::string& message) {
    [[maybe_unused]] auto written = ::write(out, message.data(), message.size());
  };
  if (!session) {
    say("E" + session.error().message + "\n");
    _exit(2);
  }
  say("R\n");
  std::string line;
  char c;
  while (::read(in, &c, 1) == 1) {
    if (c != '\n') {
      line += c;
      continue;
    }
    const std::size_t index = std::stoul(line);
    line.clear();
    const std::string folder = (fs::path(root) / students[index]).string();
    const bool vanished = inject_fault(students[index], folder);
    Report report =
        (*session)->check(Submission{folder, "", ""},
                          options.html ? (fs::path(options.out_dir) / students[index]).string() : "");
    if (vanished) {
      std::error_code ec;
      fs::rename(folder + ".away", folder, ec);
    }
    report.submission = students[index];  // not the coordinator's paths: reports are the same anywhere
    const Inputs read{inputs[index].task, submission_digest(task, report)};
    // "W<index> <why>" when the report could not be written (no newline can be in `why`).
    std::string error = write_report(options, students[index], report, read);
    std::replace(error.begin(), error.end(), '\n', ' ');
    const std::string reply =
        (error.empty() ? "D" + std::to_string(index) : "W" + std::to_string(index) + " " + error) + "\n";
    if (::write(out, reply.data(), reply.size()) < 0) break;
  }
  _exit(0);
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

bool read_result(const std::string& path, StudentResult& result) {
  std::ifstream in(path);
  if (!in) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    result.task = j.at("task").get<std::string>();
    result.verdict = j.at("verdict").get<std::string>();
    result.score = j.at("score").get<double>();
    result.max_score = j.at("max_score").get<double>();
    result.seconds = j.contains("timing") ? j["timing"].value("seconds", 0.0) : 0.0;
    result.wrong.clear();
    for (const auto& [name, term] : j.at("terms").items())
      if (term.at("status") == "wrong") result.wrong.push_back(name);
    result.codes.clear();
    for (const auto& f : j.at("findings"))
      if (f.at("severity") == "error") result.codes.push_back(f.at("code").get<std::string>());
    result.task_digest = result.submission_digest = "";
    if (j.contains("inputs")) {
      result.task_digest = j["inputs"].value("task", "");
      result.submission_digest = j["inputs"].value("submission", "");
    }
    return true;
  } catch (...) {
    return false;  // not whole: grade it again
  }
}

std::expected<std::vector<StudentResult>, GraderError> grade_class(
    const spec::Task& task, const std::string& root, const GradeOptions& options,
    const std::function<void(const GradeProgress&)>& progress, const volatile int* stop_requested) {
  std::error_code ec;
  if (!fs::is_directory(root, ec))
    return std::unexpected(GraderError{"the class folder '" + root + "' does not exist"});
  {
    // Reports inside the class folder would be taken for a student on the next run.
    const fs::path class_folder = fs::weakly_canonical(root, ec),
                   out = fs::weakly_canonical(options.out_dir, ec);
    const auto [end, _] = std::mismatch(class_folder.begin(), class_folder.end(), out.begin(), out.end());
    if (end == class_folder.end())
      return std::unexpected(GraderError{"--out '" + options.out_dir + "' is inside the class folder '" +
                                         root + "'; put the reports somewhere else"});
  }

  std::vector<std::string> students;
  {
    const std::vector<std::string> all = list_students(root);
    // The class's own files in --out (summary.json, summary.csv, index.html, a shard's
    // summary.K.json): a student folder of that name would stand where they are written.
    static const std::regex reserved(R"(summary(\.[0-9]+)?\.(json|csv)|index\.html)");
    for (const std::string& name : all)
      if (std::regex_match(name, reserved))
        return std::unexpected(GraderError{"the class folder has a student folder named '" + name +
                                           "', the name of a file grade writes for the class in --out; "
                                           "rename that folder and run again"});
    for (std::size_t i = 0; i < all.size(); ++i)
      if (static_cast<int>(i % static_cast<std::size_t>(options.shard_count)) == options.shard_index)
        students.push_back(all[i]);
  }
  auto stop_level = [&] { return stop_requested ? *stop_requested : 0; };
  // What each report is made from: a report of an earlier run counts only when it was made for
  // this task, from the same task spec and the same files.
  const std::string task_inputs = task_digest(task);
  std::vector<Inputs> inputs(students.size());
  std::vector<bool> linked(students.size(), false);
  for (std::size_t i = 0; i < students.size(); ++i) {
    const fs::path folder = fs::path(root) / students[i];
    linked[i] = fs::is_symlink(folder, ec);
    inputs[i] = {task_inputs, linked[i] ? std::string("link") : submission_digest(task, folder.string())};
  }
  std::vector<StudentResult> results(students.size());
  std::vector<std::size_t> todo;
  GradeProgress state{GradeProgress::Event::resumed, 0, students.size(), 0, 0, nullptr};
  std::vector<std::string> foreign;  // reports for another task
  for (std::size_t i = 0; i < students.size(); ++i) {
    results[i].student = students[i];
    StudentResult prior;
    prior.student = students[i];
    if (read_result(report_path(options.out_dir, students[i]), prior)) {
      if (prior.task != task.name) {
        foreign.push_back(prior.task);
        continue;
      }
      if (prior.task_digest == inputs[i].task && prior.submission_digest == inputs[i].submission) {
        results[i] = prior;
        results[i].resumed = true;
        ++state.done;
        continue;
      }
      ++state.stale;
    }
    todo.push_back(i);
  }
  if (!foreign.empty())
    return std::unexpected(
        GraderError{"--out '" + options.out_dir + "' holds reports for task '" + foreign.front() + "' (" +
                    std::to_string(foreign.size()) + " of them); this run grades '" + task.name +
                    "'. Give it another --out folder, or remove those reports to grade the class again"});
  fs::create_directories(options.out_dir, ec);
  if (ec)
    return std::unexpected(GraderError{"cannot create --out '" + options.out_dir + "': " + ec.message()});
  // An --out that cannot be written is refused before anyone is graded.
  {
    const std::string probe = (fs::path(options.out_dir) / ".grader-write-test").string();
    if (std::string error = report::write_file_atomically(probe, std::string(4096, '\n')); !error.empty())
      return std::unexpected(
          GraderError{"--out '" + options.out_dir + "' cannot be written (" + error + ")"});
    fs::remove(probe, ec);
  }
  for (std::size_t index : todo) remove_temporaries((fs::path(options.out_dir) / students[index]).string());
  if (progress && (state.done > 0 || state.stale > 0)) progress(state);
  state.event = GradeProgress::Event::graded;

  // The first report that could not be written (a full disk, a folder made read-only): no
  // submission is given out after it, those in flight finish, and the run ends with the
  // reason; every report written so far stays, so the same command resumes.
  std::string write_error;
  std::size_t unwritten = 0;
  auto not_written = [&](std::size_t index, const std::string& error) {
    ++unwritten;
    if (write_error.empty())
      write_error = "the report of '" + students[index] + "' could not be written: " + error;
  };
  auto finish = [&](std::size_t index) {
    StudentResult& r = results[index];
    read_result(report_path(options.out_dir, students[index]), r);
    ++state.done;
    state.last = &r;
    if (progress) progress(state);
  };
  // A report the coordinator writes itself (a linked folder, a timeout, a crash).
  auto write_and_finish = [&](std::size_t index, const Report& report) {
    if (std::string error = write_report(options, students[index], report, inputs[index]); !error.empty())
      not_written(index, error);
    else
      finish(index);
  };
  // A folder that is a link is not followed: its report says so, and no worker is needed.
  std::vector<std::size_t> to_grade;
  for (std::size_t index : todo) {
    if (!linked[index]) {
      to_grade.push_back(index);
      continue;
    }
    write_and_finish(index, linked_folder_report(task, students[index]));
  }
  todo = std::move(to_grade);

  const int wanted =
      options.workers > 0 ? options.workers : static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  const int pool = std::max(1, std::min<int>(wanted, static_cast<int>(todo.size())));
  // One process writes every worker's pictures; without it, each worker writes its own.
  std::unique_ptr<ImageWriter> writer;
  if (options.html && !todo.empty())
    if (auto started = ImageWriter::start()) writer = std::move(*started);
  std::vector<Worker> workers;
  auto start_worker = [&]() -> Worker {
    int down[2], up[2];
    Worker w;
    if (pipe(down) != 0) return w;
    if (pipe(up) != 0) {
      close(down[0]);
      close(down[1]);
      return w;
    }
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      close(down[1]);
      close(up[0]);
      for (const Worker& other : workers) {
        if (other.pid <= 0) continue;
        close(other.to_worker);
        close(other.from_worker);
      }
      if (writer) writer->use();
      worker_main(task, root, students, inputs, options, down[0], up[1]);
    }
    close(down[0]);
    close(up[1]);
    if (pid < 0) {
      close(down[1]);
      close(up[0]);
      return w;
    }
    w.pid = pid;
    w.to_worker = down[1];
    w.from_worker = up[0];
    w.spawned = Clock::now();
    return w;
  };
  // Ends a worker: closing its pipe lets an idle one exit; `kill_it` ends a busy one at once.
  auto stop_worker = [](Worker& w, bool kill_it, int* status = nullptr) {
    if (w.pid <= 0) return;
    close(w.to_worker);
    close(w.from_worker);
    if (kill_it) kill(w.pid, SIGKILL);
    waitpid(w.pid, status, 0);
    w = Worker{};
  };
  auto stop_all = [&] {
    for (Worker& w : workers) stop_worker(w, true);
  };
  signal(SIGPIPE, SIG_IGN);
  for (int i = 0; i < pool && !todo.empty(); ++i) workers.push_back(start_worker());
  if (!todo.empty() &&
      std::none_of(workers.begin(), workers.end(), [](const Worker& w) { return w.pid > 0; }))
    return std::unexpected(
        GraderError{std::string("cannot start a worker process: ") + std::strerror(errno)});

  std::size_t next = 0;
  auto assign = [&](Worker& w) {
    if (w.pid <= 0 || next >= todo.size() || stop_level() > 0 || !write_error.empty()) return;
    const std::string line = std::to_string(todo[next]) + "\n";
    if (::write(w.to_worker, line.data(), line.size()) == static_cast<ssize_t>(line.size())) {
      w.busy_with = static_cast<long>(todo[next]);
      w.started = Clock::now();
      ++next;
    }
  };
  for (Worker& w : workers) assign(w);
  const std::string memory_note = memory_limit_hint(options.memory_bytes);

  bool announced = false;
  while (true) {
    const auto in_flight = static_cast<std::size_t>(
        std::count_if(workers.begin(), workers.end(), [](const Worker& w) { return w.busy_with >= 0; }));
    if (stop_level() >= 2) {
      // Stop now: the submissions in flight get no report (the temporaries their workers were
      // writing are removed), and the next run grades them.
      std::vector<long> held;
      for (Worker& w : workers) {
        if (w.busy_with >= 0) held.push_back(w.busy_with);
        stop_worker(w, true);
      }
      writer.reset();  // it may hold pictures of those submissions
      for (long index : held)
        remove_temporaries((fs::path(options.out_dir) / students[static_cast<std::size_t>(index)]).string());
      return std::unexpected(
          GraderError{"stopped at once; run the same command again to grade the rest (the " +
                      std::to_string(held.size()) + " submissions in flight too)"});
    }
    if (stop_level() == 1 && !announced) {
      announced = true;
      state.event = GradeProgress::Event::stopping;
      state.in_flight = in_flight;
      if (progress) progress(state);
      state.event = GradeProgress::Event::graded;
    }
    if (in_flight == 0) break;
    std::vector<pollfd> fds;
    for (const Worker& w : workers) fds.push_back({w.pid > 0 ? w.from_worker : -1, POLLIN, 0});
    poll(fds.data(), fds.size(), 50);
    for (std::size_t k = 0; k < workers.size(); ++k) {
      Worker& w = workers[k];
      if (w.pid <= 0) continue;
      bool died = false;
      std::string startup_error;
      if (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) {
        char chunk[256];
        const ssize_t n = ::read(w.from_worker, chunk, sizeof chunk);
        if (n <= 0)
          died = true;
        else
          w.buffer.append(chunk, static_cast<std::size_t>(n));
      }
      for (std::size_t at; (at = w.buffer.find('\n')) != std::string::npos;) {
        const std::string message = w.buffer.substr(0, at);
        w.buffer.erase(0, at + 1);
        if (message.starts_with("E")) {
          startup_error = message.substr(1);
          died = true;
          continue;
        }
        if (message == "R") {  // its session is open: the clock starts now
          w.ready = true;
          w.started = Clock::now();
          continue;
        }
        if (w.busy_with >= 0) {
          if (message.starts_with("W"))
            not_written(static_cast<std::size_t>(w.busy_with), message.find(' ') == std::string::npos
                                                                   ? std::string("unknown error")
                                                                   : message.substr(message.find(' ') + 1));
          else
            finish(static_cast<std::size_t>(w.busy_with));
          w.busy_with = -1;
        }
        w.started = Clock::now();
        assign(w);
      }
      const auto now = Clock::now();
      const bool late = w.busy_with >= 0 && w.ready && options.timeout_seconds > 0 &&
                        std::chrono::duration<double>(now - w.started).count() > options.timeout_seconds;
      const bool slow_start =
          !w.ready && std::chrono::duration<double>(now - w.spawned).count() > kStartupSeconds;
      if (!startup_error.empty()) {
        stop_all();
        return std::unexpected(GraderError{with_memory_hint(startup_error, options.memory_bytes)});
      }
      if (slow_start) {
        stop_all();
        return std::unexpected(GraderError{"a worker did not open its grading session within " +
                                           std::to_string(static_cast<int>(kStartupSeconds)) + " s"});
      }
      if (!died && !late) continue;
      const long index = w.busy_with;
      const bool was_ready = w.ready;
      int status = 0;
      stop_worker(w, late, &status);
      if (!was_ready) {  // not the student's doing: it never got to the submission
        stop_all();
        return std::unexpected(GraderError{"a worker ended while opening its grading session (" +
                                           describe_ending(status, options.memory_bytes) + ")" +
                                           memory_note});
      }
      // This submission ends here; a fresh worker takes its place.
      if (index >= 0) {
        const std::string& student = students[static_cast<std::size_t>(index)];
        const Unfinished why = late                        ? Unfinished::timed_out
                               : ran_out_of_memory(status) ? Unfinished::out_of_memory
                                                           : Unfinished::crashed;
        Report report = unfinished_report(task, student, why, options.timeout_seconds,
                                          describe_ending(status, options.memory_bytes));
        write_and_finish(static_cast<std::size_t>(index), report);
      }
      if (next < todo.size() && stop_level() == 0 && write_error.empty()) {
        w = start_worker();
        assign(w);
      }
    }
  }
  for (Worker& w : workers) stop_worker(w, false);
  if (!write_error.empty()) {
    const std::size_t left = todo.size() - next + unwritten;
    return std::unexpected(
        GraderError{write_error +
                    ". Grading stopped there, and every report written before is kept: make room (or give "
                    "another --out) and run the same command again to grade the " +
                    std::to_string(left) + " submission" + (left == 1 ? "" : "s") + " without a report"});
  }
  if (stop_level() > 0)
    return std::unexpected(GraderError{"stopped; run the same command again to grade the rest"});
  return results;
}

}  // namespace grader::runner
