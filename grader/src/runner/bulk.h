// `grader grade`: a whole class at once. A coordinator process (which never touches GL) keeps a
// pool of worker processes; each worker opens one grading session (GL context, reference,
// render cache) and grades submission after submission, so start-up is paid once per worker.
// A submission that runs past the time limit, or crashes its worker, costs only itself: the
// coordinator kills that worker, writes the submission's `timeout` or `crash` report and starts
// a fresh worker. Reports are written whole or not at all, and a run that is stopped (Ctrl-C,
// kill -9) and started again grades only what has no report yet.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "grader/grader.h"

namespace grader::runner {

struct GradeOptions {
  CheckOptions check;
  std::string out_dir;
  int workers = 0;                       // 0: the number of cores
  double timeout_seconds = 60;           // per submission
  std::size_t memory_bytes = 0;          // per worker (address space); 0: no limit
  int shard_index = 0, shard_count = 1;  // grade only the students whose sorted position % count == index
  bool gradescope = false;               // also write <student>/results.json for Gradescope
  // Also write <student>/report.html and the pictures it shows (CheckOptions::Images::shown).
  bool html = true;
};

struct StudentResult {
  std::string student;  // the folder's name under the class root
  std::string verdict;
  double score = 0;
  double max_score = 0;
  std::vector<std::string> wrong;  // wrong terms
  std::vector<std::string> codes;  // codes of the error findings
  bool resumed = false;            // graded by an earlier run; its report was kept
};

struct GradeProgress {
  std::size_t done = 0, total = 0;
  const StudentResult* last = nullptr;
};

// The student folders under `root`, sorted by name: every directory that is not a link.
std::vector<std::string> list_students(const std::string& root);

std::expected<std::vector<StudentResult>, GraderError> grade_class(
    const spec::Task& task, const std::string& root, const GradeOptions& options,
    const std::function<void(const GradeProgress&)>& progress, const volatile int* stop_requested);

// Reads a report written by `grade` back into a result; false when it is missing or not whole.
bool read_result(const std::string& report_path, StudentResult& result);

}  // namespace grader::runner
