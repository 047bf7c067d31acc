// A pool of worker processes that do numbered jobs. Each worker opens what its jobs need once
// (a grading session: GL context, reference, render cache), then does job after job, so that
// start-up is paid once per worker. A job that runs past the time limit, crashes its worker or
// uses up its memory limit costs only itself: the pool kills that worker, reports the job's
// outcome and starts a fresh worker for the jobs left. The pool knows nothing of what a job
// is (a student, a report): the caller's functions do the work and keep the books.
//
// The coordinator and a worker talk over two pipes, one line a message: the coordinator sends
// "<index>" (a job); the worker says "R" once it is ready, "D<index>" when a job is done,
// "W<index> <why>" when a job's result could not be written, and "E<message>" when it cannot
// open what its jobs need.
#pragma once

#include <cstddef>
#include <expected>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "grader/problem.h"
#include "session/isolate.h"

namespace grader::runner {

class WorkerPool {
 public:
  // In a worker: does job `index`. An error says why its result could not be written
  // (newlines in it become spaces).
  using Job = std::function<Result<void>(std::size_t index)>;
  // In a worker, once, after its signals and memory limit are set: opens what the jobs need.
  // Returns the function that does each job, or why the worker cannot do any.
  using Open = std::function<Result<Job>()>;

  // How one job ended. Every job given out gets exactly one, unless the run ends in an error
  // or is stopped at once.
  struct Outcome {
    enum class Kind {
      done,           // the worker said so
      not_written,    // the worker did it but could not write its result: `why`
      timed_out,      // ran past the time limit, counted from when its worker was ready
      crashed,        // its worker ended: `why` says how (a signal, an exit status)
      out_of_memory,  // its worker reached the memory limit: `why` says so
    } kind = Kind::done;
    std::size_t job = 0;
    std::string why;  // not_written: the worker's reason; timed_out, crashed, out_of_memory: how
                      // the worker ended (describe_ending)
  };

  // How a run ended.
  struct End {
    // Why the jobs could not be done at all: no worker process could be started, a worker could
    // not open what its jobs need (its message), took longer than kStartupSeconds to, or ended
    // while it did. Every worker is killed. "" otherwise.
    std::string error;
    bool stopped_now = false;       // the second stop request: every worker was killed
    std::vector<std::size_t> held;  // when stopped_now: the jobs in flight, with no outcome
    std::size_t given_out = 0;      // how many jobs were given to a worker (the first ones)
  };

  // What the coordinator is told as a run goes, and what it is asked.
  struct Listener {
    // Each job's outcome, as it comes.
    std::function<void(const Outcome&)> outcome;
    // Asked before each job is given out, and before a worker is started again to take one:
    // false holds the jobs left back (those in flight finish). Empty: always true.
    std::function<bool()> give_out;
    // Told once, at the first stop request, how many jobs are in flight. May be empty.
    std::function<void(std::size_t in_flight)> stopping;
  };

  // A pool that runs `open` and then jobs in each worker, under `limits` (seconds: per job, from
  // when its worker is ready, <= 0 none; memory_bytes: per worker, address space, 0 none).
  // `workers`: how many processes at most (0: one per core); never more than there are jobs.
  WorkerPool(int workers, const IsolationLimits& limits, Open open)
      : workers_(workers), limits_(limits), open_(std::move(open)) {}

  // Does `jobs` and returns once none is in flight: every job done, the rest held back (by
  // `listener.give_out` or the first stop request), an error, or the second stop request.
  // `jobs`: given out in this order, each number sent to a worker as it is. None: no worker
  // is started.
  // `stop_requested`: counts stop requests (null: none). At 1 no further job starts and those
  // in flight finish; at 2 the workers are killed at once.
  // `listener`: told each outcome and the first stop request, asked before each job.
  // Returns how the run ended; every worker has ended by then.
  End run(const std::vector<std::size_t>& jobs, const volatile int* stop_requested,
          const Listener& listener) const;

  // How many workers a run of `jobs` jobs starts: `workers` (0: one per core), no more than there
  // are jobs, at least one.
  static int pool_size(int workers, std::size_t jobs);
  static int cores();

 private:
  int workers_;
  IsolationLimits limits_;
  Open open_;
};

}  // namespace grader::runner
