// Must not compile: grading a class does not reach the task's own checks (verify, mutate).
#include "checks/mutate.h"
