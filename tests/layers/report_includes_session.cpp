// Must not compile: the report writers cannot reach the process code of session/.
#include "session/isolate.h"
