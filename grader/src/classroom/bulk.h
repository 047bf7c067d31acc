// `grader grade`: a whole class at once. A coordinator process (which never touches GL) keeps a
// pool of worker processes; each worker opens one grading session (GL context, reference,
// render cache) and grades submission after submission, so start-up is paid once per worker.
// A submission that runs past the time limit, or crashes its worker, costs only itself: the
// coordinator kills that worker, writes the submission's `timeout` or `crash` report and starts
// a fresh worker. Reports are written whole or not at all, and a run that is stopped (Ctrl-C,
// kill -9) and started again grades only what has no report yet (or a report made from other
// files, or for another version of the task).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "grader/grader.h"
#include "session/isolate.h"

namespace grader::runner {

struct GradeOptions {
  CheckOptions check;
  std::string out_dir;
  int workers = 0;                                 // 0: the number of cores
  double timeout_seconds = 60;                     // per submission, from when its worker is ready
  std::size_t memory_bytes = kDefaultMemoryBytes;  // per worker (address space); 0: no limit
  int shard_index = 0, shard_count = 1;  // grade only the students whose sorted position % count == index
  bool gradescope = false;               // also write <student>/results.json for Gradescope
  // Also write <student>/report.html and the pictures it shows (CheckOptions::Images::shown).
  bool html = true;
};

// What the class's books keep of a student's report: typed, as the report holds it, and
// spelled only by the writers (the class summary, JUnit, the progress line).
struct StudentResult {
  std::string student;  // the folder's name under the class root
  std::string task;     // the task the report was made for
  Verdict verdict = Verdict::crash;
  double score = 0;
  double max_score = 0;
  double seconds = 0;                         // how long grading took (the report's timing)
  std::vector<spec::Term> wrong;              // wrong terms, by name
  std::vector<spec::SetupName> wrong_setups;  // the setups where some term is wrong, by label
  std::vector<FindingCode> codes;             // codes of the error findings, each once
  std::vector<std::string> feedback;  // each error finding as a person reads it: message, then "Try: " hint
  std::vector<Diagnostic> diagnostics;  // a compiler's errors
  // What the report was made from (`grade` reports only): digests of the task (its folder, the
  // reference, the meshes) and of the student's two shader files as the grader read them.
  std::string task_digest, submission_digest;
  bool resumed = false;  // graded by an earlier run; its report was kept
};

struct GradeProgress {
  enum class Event {
    resumed,   // before grading: `done` reports kept from an earlier run, `stale` to grade again
    graded,    // `last` is done
    stopping,  // the first stop request: the `in_flight` submissions are finished, no more
  } event = Event::graded;
  std::size_t done = 0, total = 0;
  std::size_t stale = 0;      // reports of an earlier run made from other files or another task spec
  std::size_t in_flight = 0;  // when stopping
  const StudentResult* last = nullptr;
};

// The student folders under `root`, sorted by name: every directory, and every link to a
// directory (or a link that leads nowhere), which gets a report saying it was not followed.
// Hidden folders (".git", ".DS_Store") and "__MACOSX" (what macOS's zip adds) are not students.
std::vector<std::string> list_students(const std::string& root);

// Grades every student of this shard that has no report from an earlier run made from the same
// task spec and the same files. `stop_requested` counts stop requests (Ctrl-C): at 1 no further
// submission starts and the ones in flight finish; at 2 the workers are killed at once and the
// submissions they held get no report (the next run grades them). Reports for another task in
// `out_dir` are refused, nothing graded.
Result<std::vector<StudentResult>> grade_class(const spec::Task& task, const std::string& root,
                                               const GradeOptions& options,
                                               const std::function<void(const GradeProgress&)>& progress,
                                               const volatile int* stop_requested);

// Reads a report written by `grade` back into a result (without its `student`, which the report
// does not hold); an error when it is missing or not whole. The one reader of a written report:
// the coordinator reads what its workers wrote, a resumed run what an earlier one wrote, and
// `merge` what the shards wrote.
Result<StudentResult> read_result(const std::string& report_path);

}  // namespace grader::runner