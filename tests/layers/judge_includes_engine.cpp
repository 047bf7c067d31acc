// Must not compile: the judge cannot reach the GL engine (grader/CMakeLists.txt, grader_layer).
#include "engine/engine.h"
