// Must compile: what the judge may use (so that the failures beside this are about layers).
#include "judge/diagnose.h"
#include "judge/judge.h"
#include "plan/plan.h"
#include "spec/task.h"
