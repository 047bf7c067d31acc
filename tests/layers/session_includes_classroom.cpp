// Must not compile: one submission's session knows nothing of the class that may grade it.
#include "classroom/bulk.h"
