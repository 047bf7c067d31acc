#include "core/stage_times.h"

namespace grader {
namespace {
StageTimes* g_active = nullptr;
}

StageTimes& StageTimes::operator+=(const StageTimes& o) {
  context += o.context;
  setup += o.setup;
  frontend += o.frontend;
  compile += o.compile;
  first_draw += o.first_draw;
  draws += o.draws;
  readback += o.readback;
  cache += o.cache;
  compare += o.compare;
  compare_beside += o.compare_beside;
  diagnose += o.diagnose;
  report += o.report;
  renders += o.renders;
  first_renders += o.first_renders;
  return *this;
}

StageTimes* active_stage_times() { return g_active; }
void set_active_stage_times(StageTimes* times) { g_active = times; }

}  // namespace grader
