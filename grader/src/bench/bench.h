// `grader bench`: speed and accuracy measured in one run. For each task: where the time of one
// check goes, stage by stage; the latency of `grader check` as a student runs it; bulk throughput
// and peak memory per worker; two baselines run beside it (the bare minimum and a naive harness);
// a class of distinct programs with Mesa's shader cache off, throughput and stage table
// (--distinct); an instructor's own class (--class DIR: grade, the xargs loop of check, the bare
// minimum, the stage table, the slowest students); the time of `grader mutate` with one worker
// and with several (--mutate); and
// sweeps of the settings (resolution, scene set, backend, llvmpipe threads) against the error
// they cost (mistakes missed, correct formulations failed, worst tolerance excess).
//
// Every measurement that touches GL runs in a child process, so each starts from nothing and the
// settings that Mesa reads once (LP_NUM_THREADS, GALLIUM_DRIVER) can differ between points.
#pragma once

#include <expected>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grader/problem.h"

namespace grader::bench {

inline const char* const kSweepAxes[] = {"resolution", "scenes", "backend", "threads"};

struct BenchOptions {
  std::vector<std::string> tasks;  // names or folders; empty: every shipped task
  bool quick = false;              // a few repetitions only (for tests)
  bool sweep_only = false;         // skip stages, latency, bulk and baselines
  bool distinct = false;           // also grade a class of distinct programs, Mesa's cache off
  bool mutate = false;             // also time `grader mutate` of each task
  int mutate_runs = 0;             // its runs per worker count; 0: 3 (quick: 1)
  std::string samples_root;        // the sample corpus: <root>/<task>/<sample>/
  std::string class_dir;           // --class: an instructor's class, one folder a student; only it is timed
  std::string grader_binary;       // run for check latency and the naive harness
  int workers = 0;                 // bulk; 0: the number of cores
  int bulk_submissions = 0;        // at least this many in the bulk run; 0: 200 (quick: 6)
  int latency_runs = 0;            // `grader check` runs; 0: 5 (quick: 1)
  int naive_renders = 0;           // fresh-process renders timed; 0: 8 (quick: 2)
  std::vector<std::string> sweep;  // axes (kSweepAxes); empty: none
  std::vector<int> resolutions;    // empty: 32 64 256 and the task's (quick: 32 and the task's)
  std::vector<std::string> backends = {"egl", "osmesa", "softpipe"};
  std::vector<int> threads;  // LP_NUM_THREADS; empty: 1 2
  bool scaling = false;          // also grade classes of growing size, distinct programs (bench/plots.h)
  std::vector<int> class_sizes;  // their sizes; empty: 25 50 100 200 (quick: 3 6)
  std::string plots_dir;         // write the curves measured as SVG here (bench/plots.h); empty: none
};

// The comma-separated lists of the command line ("all" and "none" for the axes) read into
// `options`; a problem (in no file) at the first item that is not a whole number.
Result<void> parse_lists(BenchOptions& options, const std::string& axes, const std::string& resolutions,
                         const std::string& backends, const std::string& threads,
                         const std::string& class_sizes = "");

// A problem with the options (unknown task, bad sweep value): the one for exit code 2. A task
// that does not load gives its own problem, with its place.
Result<void> validate(BenchOptions& options);

// Runs everything, printing tables to `text` as it goes; the whole result as JSON.
Result<nlohmann::json> run(const BenchOptions& options, std::ostream& text);

// The naive harness's unit of work, run as `grader bench-render` in a fresh process: one context,
// one program, one mesh, one pass drawn and read back, the floats written to `out`.
int render_one(const std::string& task, const std::string& folder, const std::string& setup,
               const std::string& pass, int resolution, const std::string& out);

}  // namespace grader::bench
