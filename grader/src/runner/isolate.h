// Runs work in a child process with a wall-clock limit and a memory limit, so an endless loop
// in a student's shader, a driver crash or running out of memory ends only that child.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace grader::runner {

// The default memory limit of `check` and of each `grade` worker. A grading session maps about
// 0.9 GB of address space (llvmpipe on 2 cores, libraries included; each further core's render
// thread adds some 70 MB), so 4 GiB leaves room and still stops a runaway shader (a huge array,
// a compiler that unrolls without end) long before the machine runs short.
inline constexpr std::size_t kDefaultMemoryBytes = std::size_t{4096} << 20;

struct IsolationLimits {
  double seconds = 60.0;                           // wall clock; <= 0: none
  std::size_t memory_bytes = kDefaultMemoryBytes;  // address space; 0: none
};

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
  enum class Ending { exited, timed_out, crashed, not_started } ending = Ending::not_started;
  int exit_code = -1;          // when exited
  int signal = 0;              // when crashed
  bool out_of_memory = false;  // crashed at its memory limit
  std::string message;         // what happened, in words
};

// Forks; the child runs `work` and exits with its return value. Call it before any GL context
// exists in this process.
IsolationResult run_isolated(const std::function<int()>& work, const IsolationLimits& limits);

}  // namespace grader::runner
