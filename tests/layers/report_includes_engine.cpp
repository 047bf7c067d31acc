// Must not compile: the report writers cannot reach the GL engine.
#include "engine/engine.h"
