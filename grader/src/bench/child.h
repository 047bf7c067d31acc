// Helpers of `grader bench`: work in a forked child process (each measurement starts from no GL
// context; Mesa's environment can differ per child), other programs timed from outside, memory.
#pragma once

#include <chrono>
#include <expected>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "grader/problem.h"

namespace grader::bench {

using Environment = std::vector<std::pair<std::string, std::string>>;

// Forks; the child sets `environment`, runs `work` and sends its result back: the JSON, or the
// problem that stopped it (its place and words as they were). The caller must hold no GL context
// (this process never makes one). A child that crashes, or that a library's exception stops, is
// an error too.
Result<nlohmann::json> in_child(const std::function<Result<nlohmann::json>()>& work,
                                const Environment& environment = {});

// Runs a program (its output discarded) and waits: the wall time in seconds and the exit code.
struct ProcessRun {
  double seconds = 0;
  int exit_code = -1;
  double peak_rss_mb = 0;  // of the largest process in its tree (wait4's ru_maxrss)
};
ProcessRun run_process(const std::vector<std::string>& argv, const Environment& environment = {});

// This process's peak resident memory (VmHWM), MiB.
double peak_rss_mb();
double seconds_since(const std::chrono::steady_clock::time_point& start);

double median(std::vector<double> values);

}  // namespace grader::bench
