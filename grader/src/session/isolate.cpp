#include "session/isolate.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <new>
#include <sstream>
#include <thread>

#include "engine/context.h"

namespace grader::runner {

void limit_memory(std::size_t bytes) {
  if (bytes == 0) return;
  const rlimit limit{bytes, bytes};
  setrlimit(RLIMIT_AS, &limit);
  // Running into the limit in C++ code ends the process with a status the watcher can name,
  // rather than an abort (or a caught exception) that looks like any other failure.
  std::set_new_handler([] { _exit(kOutOfMemoryStatus); });
}

bool ran_out_of_memory(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == kOutOfMemoryStatus; }

std::string describe_ending(int status, std::size_t memory_bytes) {
  if (WIFSIGNALED(status))
    return std::string("signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) +
           ")";
  if (ran_out_of_memory(status))
    return "it used up the memory limit of " + std::to_string(memory_bytes >> 20) + " MB";
  return "the worker exited with status " + std::to_string(WEXITSTATUS(status));
}

std::string seconds_text(double seconds) {
  std::ostringstream text;
  text << seconds;
  return text.str();
}

std::string with_memory_hint(const std::string& message, std::size_t memory_bytes) {
  // Not where the backend's library is missing: no memory limit explains that.
  return message.starts_with("no rendering backend") && !engine::says_not_installed(message)
             ? message + memory_limit_hint(memory_bytes)
             : message;
}

std::string memory_limit_hint(std::size_t memory_bytes, const std::string& option) {
  if (memory_bytes == 0) return "";
  return " (grading may use " + std::to_string(memory_bytes >> 20) +
         " MB of address space: if the GL driver needs "
         "more, raise " +
         option + ", or give 0 for no limit)";
}

IsolationResult ending_at_limit(int status, int done_code, bool ready, double seconds) {
  IsolationResult result;
  // It finished (and delivered its report) before the limit struck: not a timeout.
  if (done_code >= 0 || WIFEXITED(status)) {
    result.ending = IsolationResult::Ending::exited;
    result.exit_code = done_code >= 0 ? done_code : WEXITSTATUS(status);
  } else if (!ready) {
    result.ending = IsolationResult::Ending::slow_start;
    result.message = "the grader could not open its grading session within " +
                     std::to_string(static_cast<int>(seconds)) + " s";
  } else {
    result.ending = IsolationResult::Ending::timed_out;
    result.message = "it ran longer than " + seconds_text(seconds) + " s";
  }
  return result;
}

namespace {

// In the child: its own process group, ended with the grader, under the memory limit; runs the
// work, tells the parent "R" when it is ready and "D" with the exit code when it is done.
[[noreturn]] void child_body(const std::function<int(const std::function<void()>& ready)>& work,
                             const IsolationLimits& limits, int ready_fd) {
  setpgid(0, 0);                     // its own group, so a timeout also ends what it started
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // and it ends with the grader, however that ends
  limit_memory(limits.memory_bytes);
  auto ready = [ready_fd] { [[maybe_unused]] const ssize_t n = ::write(ready_fd, "R", 1); };
  int code = 2;
  try {
    code = work(ready);
  } catch (...) {
    code = 2;
  }
  std::fflush(nullptr);
  // "D" and the exit code: the work is done (its report delivered), so a time limit that
  // strikes while the process ends is not a timeout.
  const char done[2] = {'D', static_cast<char>(code)};
  [[maybe_unused]] const ssize_t n = ::write(ready_fd, done, sizeof done);
  _exit(code);
}

// How a child that ended on its own ended: exited, out of memory, or killed by a signal.
IsolationResult ending_of(int status, const IsolationLimits& limits) {
  IsolationResult result;
  if (ran_out_of_memory(status) && limits.memory_bytes > 0) {
    result.ending = IsolationResult::Ending::crashed;
    result.out_of_memory = true;
    result.message = describe_ending(status, limits.memory_bytes);
  } else if (WIFEXITED(status)) {
    result.ending = IsolationResult::Ending::exited;
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.ending = IsolationResult::Ending::crashed;
    result.signal = WTERMSIG(status);
    result.message = std::string("the worker process died of signal ") + std::to_string(result.signal) +
                     " (" + strsignal(result.signal) + ")";
  }
  return result;
}

// In the parent: waits for `child`, listening on `from_child`, and kills it past its time (the
// limit from when it is ready; before that the start-up allowance, or the limit if longer).
IsolationResult watch_child(pid_t child, int from_child, const IsolationLimits& limits) {
  auto start = std::chrono::steady_clock::now();
  bool ready = false;
  int done_code = -1;  // the exit code the work reported as done with, -1 until then
  // Reads what the child has said: "R" (ready: the student's time starts now), "D" and a code.
  auto listen = [&] {
    for (char byte; ::read(from_child, &byte, 1) == 1;) {
      if (byte == 'R' && !ready) {
        ready = true;
        start = std::chrono::steady_clock::now();
      } else if (byte == 'D' && ::read(from_child, &byte, 1) == 1) {
        done_code = static_cast<unsigned char>(byte);
      }
    }
  };
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(child, &status, WNOHANG);
    if (done == child) break;
    if (done < 0 && errno != EINTR) {
      IsolationResult lost;
      lost.message = std::string("lost the worker process: ") + std::strerror(errno);
      return lost;
    }
    listen();
    if (done_code >= 0 && !limits.wait_for_exit) {
      IsolationResult finished;
      finished.ending = IsolationResult::Ending::exited;
      finished.exit_code = done_code;
      return finished;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double allowed = ready ? limits.seconds : std::max(limits.seconds, kStartupSeconds);
    if (limits.seconds > 0 && elapsed > allowed) {
      kill(-child, SIGKILL);
      kill(child, SIGKILL);
      waitpid(child, &status, 0);
      listen();  // what it said before the kill
      return ending_at_limit(status, done_code, ready, allowed);
    }
    // Until the child says something or ends (its end closes the pipe), at most until its time
    // is up and no more than 20 ms (a sleep of its own here measured 2 to 20 ms late).
    const double left = limits.seconds > 0 ? allowed - elapsed : 1.0;
    pollfd said{from_child, POLLIN, 0};
    const int woke = poll(&said, 1, std::clamp(static_cast<int>(left * 1000) + 1, 1, 20));
    // The pipe closed: the child is ending; waitpid above sees it end (a moment later).
    if (woke > 0 && (said.revents & (POLLHUP | POLLERR)) != 0 && (said.revents & POLLIN) == 0)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return ending_of(status, limits);
}

}  // namespace

IsolationResult run_isolated(const std::function<int(const std::function<void()>& ready)>& work,
                             const IsolationLimits& limits) {
  IsolationResult result;
  int ready_pipe[2];
  if (pipe2(ready_pipe, O_CLOEXEC) != 0) {
    result.message = std::string("cannot start a worker process: ") + std::strerror(errno);
    return result;
  }
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) {
    result.message = std::string("cannot start a worker process: ") + std::strerror(errno);
    close(ready_pipe[0]);
    close(ready_pipe[1]);
    return result;
  }
  if (child == 0) {
    close(ready_pipe[0]);
    child_body(work, limits, ready_pipe[1]);
  }
  close(ready_pipe[1]);
  fcntl(ready_pipe[0], F_SETFL, O_NONBLOCK);
  result = watch_child(child, ready_pipe[0], limits);
  close(ready_pipe[0]);
  return result;
}

}  // namespace grader::runner
