// `grader serve` from the command line: the tasks loaded, the worker pool started, the server
// listening until Ctrl-C or SIGTERM; and `grader serve-worker`, the worker (serve/worker.h).
#pragma once

#include <string>
#include <vector>

#include "serve/server.h"

namespace grader::serve {

struct ServeCommand {
  std::vector<std::string> tasks;  // names or folders; none: every task the grader has
  ServeOptions server;
  int workers = 0;                 // 0: one per core
  double timeout = 20;             // seconds per check
  std::size_t queue = 32;
  std::size_t memory_bytes = 0;    // per worker, address space
  std::string backend = "egl";
  std::string cache_dir;           // "" none
  std::string token_file;
  bool sandbox = true;
};

// Serves until `*stop` is non-zero (a signal handler's count); prints where it listens on
// standard output. Returns the exit status (0; 2 when it cannot start).
int run_serve(const ServeCommand& command, const volatile int* stop);

}  // namespace grader::serve
