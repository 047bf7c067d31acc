#include "runner/bulk.h"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <new>
#include <sstream>

#include <nlohmann/json.hpp>

#include "report/gradescope.h"
#include "report/html.h"
#include "report/json.h"
#include "runner/image_writer.h"
#include "runner/session.h"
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
  Clock::time_point started;
  std::string buffer;
};

std::string report_path(const std::string& out_dir, const std::string& student) {
  return (fs::path(out_dir) / student / "report.json").string();
}

// The report, and beside it report.html and Gradescope's results.json when asked for. The JSON
// report is written last: its presence means the student is done.
bool write_report(const GradeOptions& options, const std::string& student, const Report& report) {
  if (options.html &&
      !report::write_file_atomically((fs::path(options.out_dir) / student / "report.html").string(),
                                     report::submission_html(report))
           .empty())
    return false;
  if (options.gradescope) {
    const std::string results = report::gradescope_results(report).dump(2) + "\n";
    if (!report::write_file_atomically((fs::path(options.out_dir) / student / "results.json").string(),
                                       results)
             .empty())
      return false;
  }
  const std::string json = report::to_json(report).dump(2) + "\n";
  return report::write_file_atomically(report_path(options.out_dir, student), json).empty();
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

// A worker's exit status when it reached its memory limit.
constexpr int kOutOfMemoryStatus = 86;

// For the tests of isolation: GRADER_FAULT_INJECTION="segv:NAME" (or abort:, hang:, oom:) makes
// the worker crash, abort, hang or take all memory when it reaches the student NAME, as a driver
// might.
void inject_fault(const std::string& student) {
  const char* spec = std::getenv("GRADER_FAULT_INJECTION");
  if (spec == nullptr) return;
  // A comma-separated list of kind:student.
  std::string kind;
  std::stringstream list(spec);
  for (std::string item; std::getline(list, item, ',');) {
    const auto colon = item.find(':');
    if (colon != std::string::npos && item.substr(colon + 1) == student) kind = item.substr(0, colon);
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
}

// The worker: one session, then submission after submission until its pipe closes.
[[noreturn]] void worker_main(const spec::Task& task, const std::string& root,
                              const std::vector<std::string>& students, const GradeOptions& options, int in,
                              int out) {
  signal(SIGINT, SIG_IGN);           // the coordinator decides when to stop
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // and a coordinator killed with -9 takes its workers along
  if (getppid() == 1) _exit(0);
  if (options.memory_bytes > 0) {
    const rlimit limit{options.memory_bytes, options.memory_bytes};
    setrlimit(RLIMIT_AS, &limit);
    // Running into the limit in C++ code ends the worker with a status the coordinator can
    // name, rather than an abort that looks like any other crash.
    std::set_new_handler([] { _exit(kOutOfMemoryStatus); });
  }
  CheckOptions check_options = options.check;
  check_options.images = CheckOptions::Images::shown;  // the pictures report.html shows, no more
  auto session = Session::open(task, check_options);
  if (!session) {
    const std::string message = "E" + session.error().message + "\n";
    [[maybe_unused]] auto written = ::write(out, message.data(), message.size());
    _exit(2);
  }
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
    inject_fault(students[index]);
    Report report =
        (*session)->check(Submission{folder, "", ""},
                          options.html ? (fs::path(options.out_dir) / students[index]).string() : "");
    report.submission = students[index];  // not the coordinator's paths: reports are the same anywhere
    const std::string reply =
        (write_report(options, students[index], report) ? "D" : "W") + std::to_string(index) + "\n";
    if (::write(out, reply.data(), reply.size()) < 0) break;
  }
  _exit(0);
}

}  // namespace

std::vector<std::string> list_students(const std::string& root) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    if (entry.is_symlink(ec) || !entry.is_directory(ec)) continue;
    out.push_back(entry.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool read_result(const std::string& path, StudentResult& result) {
  std::ifstream in(path);
  if (!in) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    result.verdict = j.at("verdict").get<std::string>();
    result.score = j.at("score").get<double>();
    result.max_score = j.at("max_score").get<double>();
    result.wrong.clear();
    for (const auto& [name, term] : j.at("terms").items())
      if (term.at("status") == "wrong") result.wrong.push_back(name);
    result.codes.clear();
    for (const auto& f : j.at("findings"))
      if (f.at("severity") == "error") result.codes.push_back(f.at("code").get<std::string>());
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
  fs::create_directories(options.out_dir, ec);
  if (ec) return std::unexpected(GraderError{"cannot create " + options.out_dir});

  std::vector<std::string> students;
  {
    const std::vector<std::string> all = list_students(root);
    for (std::size_t i = 0; i < all.size(); ++i)
      if (static_cast<int>(i % static_cast<std::size_t>(options.shard_count)) == options.shard_index)
        students.push_back(all[i]);
  }
  std::vector<StudentResult> results(students.size());
  std::vector<std::size_t> todo;
  GradeProgress state{0, students.size(), nullptr};
  for (std::size_t i = 0; i < students.size(); ++i) {
    results[i].student = students[i];
    if (read_result(report_path(options.out_dir, students[i]), results[i])) {
      results[i].resumed = true;
      ++state.done;
    } else {
      todo.push_back(i);
      remove_temporaries((fs::path(options.out_dir) / students[i]).string());
    }
  }
  if (progress && state.done > 0) progress(state);

  const int wanted =
      options.workers > 0 ? options.workers : static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  const int pool = std::max(1, std::min<int>(wanted, static_cast<int>(todo.size())));
  // One process writes every worker's pictures; without it, each worker writes its own.
  std::unique_ptr<ImageWriter> writer;
  if (options.html && !todo.empty())
    if (auto started = ImageWriter::start()) writer = std::move(*started);
  std::vector<Worker> workers;
  std::string startup_error;
  auto start_worker = [&]() -> Worker {
    int down[2], up[2];
    Worker w;
    if (pipe(down) != 0 || pipe(up) != 0) return w;
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      close(down[1]);
      close(up[0]);
      for (const Worker& other : workers) {
        close(other.to_worker);
        close(other.from_worker);
      }
      if (writer) writer->use();
      worker_main(task, root, students, options, down[0], up[1]);
    }
    close(down[0]);
    close(up[1]);
    w.pid = pid;
    w.to_worker = down[1];
    w.from_worker = up[0];
    return w;
  };
  auto stop_worker = [](Worker& w, bool kill_it) {
    close(w.to_worker);
    close(w.from_worker);
    if (kill_it) kill(w.pid, SIGKILL);
    waitpid(w.pid, nullptr, 0);
    w.pid = -1;
  };
  auto finish = [&](std::size_t index) {
    StudentResult& r = results[index];
    read_result(report_path(options.out_dir, students[index]), r);
    ++state.done;
    state.last = &r;
    if (progress) progress(state);
  };
  signal(SIGPIPE, SIG_IGN);
  for (int i = 0; i < pool && !todo.empty(); ++i) workers.push_back(start_worker());

  std::size_t next = 0;
  auto assign = [&](Worker& w) {
    if (next >= todo.size() || (stop_requested && *stop_requested)) return;
    const std::string line = std::to_string(todo[next]) + "\n";
    if (::write(w.to_worker, line.data(), line.size()) == static_cast<ssize_t>(line.size())) {
      w.busy_with = static_cast<long>(todo[next]);
      w.started = Clock::now();
      ++next;
    }
  };
  for (Worker& w : workers) assign(w);

  while (true) {
    const bool any_busy =
        std::any_of(workers.begin(), workers.end(), [](const Worker& w) { return w.busy_with >= 0; });
    if (!any_busy) break;
    std::vector<pollfd> fds;
    for (const Worker& w : workers) fds.push_back({w.from_worker, POLLIN, 0});
    poll(fds.data(), fds.size(), 50);
    for (std::size_t k = 0; k < workers.size(); ++k) {
      Worker& w = workers[k];
      bool died = false;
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
        if (!message.empty() && message[0] == 'E') {
          startup_error = message.substr(1);
          died = true;
          continue;
        }
        if (w.busy_with >= 0) {
          finish(static_cast<std::size_t>(w.busy_with));
          w.busy_with = -1;
        }
        assign(w);
      }
      const bool late =
          w.busy_with >= 0 && options.timeout_seconds > 0 &&
          std::chrono::duration<double>(Clock::now() - w.started).count() > options.timeout_seconds;
      if (!died && !late) continue;
      // This submission ends here; a fresh worker takes its place.
      if (!startup_error.empty()) {
        for (Worker& other : workers)
          if (other.pid > 0) stop_worker(other, true);
        return std::unexpected(GraderError{startup_error});
      }
      const long index = w.busy_with;
      int status = 0;
      if (late) kill(w.pid, SIGKILL);
      close(w.to_worker);
      close(w.from_worker);
      waitpid(w.pid, &status, 0);
      if (index >= 0) {
        std::string what;
        if (WIFSIGNALED(status))
          what = std::string("signal ") + std::to_string(WTERMSIG(status)) + " (" +
                 strsignal(WTERMSIG(status)) + ")";
        else if (WEXITSTATUS(status) == kOutOfMemoryStatus)
          what = "it used up the memory limit of " + std::to_string(options.memory_bytes >> 20) + " MB";
        else
          what = "the worker exited with status " + std::to_string(WEXITSTATUS(status));
        Report report = unfinished_report(task, students[static_cast<std::size_t>(index)], late,
                                          options.timeout_seconds, what);
        write_report(options, students[static_cast<std::size_t>(index)], report);
        finish(static_cast<std::size_t>(index));
      }
      w = start_worker();
      assign(w);
    }
  }
  for (Worker& w : workers)
    if (w.pid > 0) stop_worker(w, false);
  if (stop_requested && *stop_requested)
    return std::unexpected(GraderError{"stopped; run the same command again to grade the rest"});
  return results;
}

}  // namespace grader::runner
