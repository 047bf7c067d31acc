// The worker processes of `grader serve` (serve/worker.h), seen from the server: a queue of
// checks, bounded, handed to workers as they are free; each check's answer given to its
// callback. A check that runs past the time limit has its worker killed; a worker that dies
// (a crash, its memory limit) costs only the check it held; either way a fresh worker takes
// its place. Workers are programs of their own (the grader run as `grader serve-worker`), not
// forks of the server, whose threads (the HTTP library's) a fork would not carry.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "grader/grader.h"
#include "serve/worker.h"

namespace grader::serve {

struct CheckRequest {
  std::size_t task = 0;  // the task's number in WorkerOptions::tasks
  std::array<InMemoryFile, 2> files;
  bool page = false;  // the HTML page as well, pictures inlined
};

// How a check ended.
struct CheckAnswer {
  enum class Kind {
    report,         // the worker's report: `report_json`, `html`
    failed,         // the worker could not check it (its task's session does not open): `why`
    timed_out,      // ran past the time limit; its worker was killed
    out_of_memory,  // its worker reached its memory limit
    crashed,        // its worker died: `why` says how
    stopped,        // the server is stopping, or no worker can start: `why`
  } kind = Kind::report;
  std::string report_json, html;
  std::string why;
  double seconds = 0;  // from when a worker took it to its answer
};

struct PoolOptions {
  int workers = 1;
  WorkerOptions worker;
  double seconds = 20;      // per check, from when a worker takes it; <= 0 none
  std::size_t queue = 32;   // checks waiting for a worker, at most
  // The program and arguments that start a worker (by default this program, "serve-worker").
  std::vector<std::string> command;
};

struct PoolStatus {
  int workers = 0, ready = 0, busy = 0;
  std::size_t queued = 0;
  std::string trouble;  // why workers cannot start, when none is ready
  double mean_check_seconds = 0;  // of the last checks, for a Retry-After
};

class CheckPool {
 public:
  using Done = std::function<void(CheckAnswer)>;
  // Starts the workers (they get ready in the background: status() says when).
  static Result<std::unique_ptr<CheckPool>> start(const PoolOptions& options);
  // Ends every worker; checks not answered yet are answered `stopped`, and later ones are
  // refused. Once is enough; the destructor does it too.
  void stop();
  ~CheckPool();
  CheckPool(const CheckPool&) = delete;
  CheckPool& operator=(const CheckPool&) = delete;

  // Queues a check; `done` is called once with its answer, on the pool's own thread. False (and
  // `done` never called) when the queue is full.
  bool submit(CheckRequest request, Done done);
  PoolStatus status() const;
  // PoolOptions::seconds.
  double time_limit() const;
  // The process ids of the workers (tests kill one in the middle of a check).
  std::vector<int> worker_pids() const;

 private:
  struct State;
  explicit CheckPool(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace grader::serve
