// Runs work in a child process with a wall-clock limit and a memory limit, so an endless loop
// in a student's shader, a driver crash or running out of memory ends only that child.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "core/limits.h"

namespace grader::runner {

// kDefaultMemoryBytes, the default memory limit, is in core/limits.h.

struct IsolationLimits {
  double seconds = 60.0;  // wall clock, from when the work says it is ready; <= 0: none
  std::size_t memory_bytes = kDefaultMemoryBytes;  // address space; 0: none
  // false: return as soon as the work says it is done (its report delivered), while the child
  // process still ends (a GL driver's threads, a large heap: some milliseconds), and leave the
  // child unreaped: for a caller that exits next (`grader check`), never for one that loops.
  bool wait_for_exit = true;
};

// How long a child may take to get ready (its GL context and the reference): a cold driver on a
// loaded machine is slow, but not this slow. The grader's own start-up, not the student's time.
inline constexpr double kStartupSeconds = 180;

// What to tell a person whose grading could not start under a memory limit: the GL driver
// itself may need more than the limit allows ("" when there is no limit).
std::string memory_limit_hint(std::size_t memory_bytes, const std::string& option = "--memory-mb");
// `message` with that hint where it says that no GL context could be made (what a memory limit
// below the driver's needs looks like); any other message as it is.
std::string with_memory_hint(const std::string& message, std::size_t memory_bytes);

// A number of seconds as a person wrote it: 0.3, 60.
std::string seconds_text(double seconds);

// The exit status of a child that reached its memory limit in C++ code (operator new failed):
// the watcher reports it as a crash that used up the memory limit, not as the grader's error.
inline constexpr int kOutOfMemoryStatus = 86;

// In the child: caps its address space at `bytes` (0: nothing) and makes a failed allocation
// end it with kOutOfMemoryStatus.
void limit_memory(std::size_t bytes);

// Whether a child that ended with `status` (from waitpid) reached its memory limit.
bool ran_out_of_memory(int status);
// Words for a child that ended with `status`, for a crash report.
std::string describe_ending(int status, std::size_t memory_bytes);

struct IsolationResult {
  // timed_out: the work ran past its limit after it was ready; slow_start: it never got ready.
  enum class Ending { exited, timed_out, slow_start, crashed, not_started } ending = Ending::not_started;
  int exit_code = -1;          // when exited
  int signal = 0;              // when crashed
  bool out_of_memory = false;  // crashed at its memory limit
  std::string message;         // what happened, in words
};

// How a child that was stopped at its limit of `seconds` ended (`status` from waitpid): done, when
// it had said so (`done_code`, its exit code, -1 when it had not) or had exited before the kill
// landed; else slow_start when it never got `ready`, and timed_out when it did.
IsolationResult ending_at_limit(int status, int done_code, bool ready, double seconds);

// Forks; the child runs `work` and exits with its return value. `work` calls `ready()` once its
// own set-up is done (a grading session open): the time limit counts from then, so a slow
// start-up of the grader never reads as the student's shader taking too long. Work that never
// calls it is timed from the start. Call this before any GL context exists in this process.
IsolationResult run_isolated(const std::function<int(const std::function<void()>& ready)>& work,
                             const IsolationLimits& limits);
// Work with no set-up of its own: timed from the start.
inline IsolationResult run_isolated(const std::function<int()>& work, const IsolationLimits& limits) {
  return run_isolated(
      [&](const std::function<void()>& ready) {
        ready();
        return work();
      },
      limits);
}

}  // namespace grader::runner
