// Must not compile: the report writers cannot reach the process code of runner/.
#include "runner/isolate.h"
