// Runs work in a child process with a wall-clock limit and a memory limit, so an endless loop
// in a student's shader, a driver crash or running out of memory ends only that child.
#pragma once

#include <functional>
#include <string>

namespace grader::runner {

struct IsolationLimits {
  double seconds = 60.0;         // wall clock; <= 0: none
  std::size_t memory_bytes = 0;  // address space; 0: none
};

struct IsolationResult {
  enum class Ending { exited, timed_out, crashed, not_started } ending = Ending::not_started;
  int exit_code = -1;   // when exited
  int signal = 0;       // when crashed
  std::string message;  // what happened, in words
};

// Forks; the child runs `work` and exits with its return value. Call it before any GL context
// exists in this process.
IsolationResult run_isolated(const std::function<int()>& work, const IsolationLimits& limits);

}  // namespace grader::runner
