// Where the time of a grading goes, stage by stage, for `grader bench`. Nothing is measured
// unless a StageTimes is made active (set_active_stage_times); then each instrumented stage
// adds its wall time, at the cost of two clock reads.
#pragma once

#include <chrono>
#include <cstddef>

namespace grader {

struct StageTimes {
  double context = 0;     // the GL context and the engine (Session::open)
  double setup = 0;       // the reference (glslang, GL program), the meshes: the rest of Session::open
  double frontend = 0;    // glslang: parse, link, reflection, the interface check
  double compile = 0;     // the GL driver's compile and link of the submission
  double first_draw = 0;  // the first draw of each program: llvmpipe compiles it (JIT)
  double draws = 0;       // every later draw, up to glFinish
  double readback = 0;    // glReadPixels and the row flip
  double cache = 0;       // loading and storing renders of the grader's own programs on disk
  double compare = 0;     // judging: tolerance images, comparison, term verdicts, as the check waits for it
  // Judging done on a thread of its own while the draws go on (session/session.cpp): not part of
  // the check's time, and so in no sum of the stages; what the check still waits for is `compare`.
  double compare_beside = 0;
  double diagnose = 0;    // matching wrong terms against the mistake library (renders excluded)
  double report = 0;      // the JSON report and the terminal summary (timed by the caller)
  std::size_t renders = 0;
  std::size_t first_renders = 0;

  StageTimes& operator+=(const StageTimes& o);
};

// The accumulator the instrumented code adds to, or nullptr (the default: nothing measured).
StageTimes* active_stage_times();
void set_active_stage_times(StageTimes* times);

// Adds the time from its construction to its destruction to one field of the active
// accumulator; does nothing when none is active.
class StageTimer {
 public:
  explicit StageTimer(double StageTimes::*field) : times_(active_stage_times()), field_(field) {
    if (times_) start_ = std::chrono::steady_clock::now();
  }
  ~StageTimer() { stop(); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;
  void stop() {
    if (!times_) return;
    times_->*field_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    times_ = nullptr;
  }

 private:
  StageTimes* times_;
  double StageTimes::*field_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace grader
