#include "runner/isolate.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

namespace grader::runner {

IsolationResult run_isolated(const std::function<int()>& work, const IsolationLimits& limits) {
  IsolationResult result;
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) {
    result.message = std::string("cannot start a worker process: ") + std::strerror(errno);
    return result;
  }
  if (child == 0) {
    setpgid(0, 0);                     // its own group, so a timeout also ends what it started
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // and it ends with the grader, however that ends
    if (limits.memory_bytes > 0) {
      const rlimit limit{limits.memory_bytes, limits.memory_bytes};
      setrlimit(RLIMIT_AS, &limit);
    }
    int code = 2;
    try {
      code = work();
    } catch (...) {
      code = 2;
    }
    std::fflush(nullptr);
    _exit(code);
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(child, &status, WNOHANG);
    if (done == child) break;
    if (done < 0 && errno != EINTR) {
      result.message = std::string("lost the worker process: ") + std::strerror(errno);
      return result;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (limits.seconds > 0 && elapsed > limits.seconds) {
      kill(-child, SIGKILL);
      kill(child, SIGKILL);
      waitpid(child, &status, 0);
      result.ending = IsolationResult::Ending::timed_out;
      result.message = "it ran longer than " + std::to_string(static_cast<int>(limits.seconds)) + " s";
      return result;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(elapsed < 1.0 ? 2 : 20));
  }
  if (WIFEXITED(status)) {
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

}  // namespace grader::runner
