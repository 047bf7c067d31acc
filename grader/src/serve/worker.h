// A serve worker: a process of its own (`grader serve-worker`, started by serve/pool.h), which
// opens a grading session per task, enters its sandbox (serve/sandbox.h) and then checks
// submission after submission that the server sends over the pipe, answering each with the
// report's JSON and its HTML page (serve/protocol.h). Sessions are opened as their tasks are
// first asked for, up to kSessionsPerWorker, the least recently used closed beyond that.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "grader/grader.h"

namespace grader::serve {

// What a worker opens: its tasks (as the server numbers them) and how it grades.
struct WorkerOptions {
  std::vector<std::string> tasks;  // task folders or names, as load_task takes them
  CheckOptions check;              // images: the ones the page shows
  std::size_t memory_bytes = 0;    // its address-space limit; 0 none
  std::size_t open_at_start = 1;   // how many of the tasks it opens before it says it is ready
  bool sandbox = true;             // enter_sandbox once ready (off: tests that need a debugger)
  std::string image_writer;        // the image writer's name (runner::ImageWriter), "" none
};

// How many grading sessions (a GL context each, the reference's renders) a worker keeps open.
inline constexpr std::size_t kSessionsPerWorker = 4;

// The worker's file descriptors: requests come in on kRequestFd, answers go out on kAnswerFd
// (its standard output is left to messages, so nothing a library prints can break a frame).
inline constexpr int kRequestFd = 3;
inline constexpr int kAnswerFd = 4;

// The worker's life (`grader serve-worker`, no arguments): its options come as the first frame
// ('O', options_frame), then requests. Returns its exit status once the server closes the pipe
// (0), or when it cannot start (2, after an 'F' frame that says why).
int worker_main();

// The first frame a worker is sent: `options`, as JSON.
std::string options_frame(const WorkerOptions& options);

}  // namespace grader::serve
