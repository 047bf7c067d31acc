#include "engine/gl_api.h"

#include <string>

namespace grader::engine {

const char* GlApi::load(ProcLoader loader, void* user) {
#define GRADER_GL_LOAD(type, name)                         \
  name = reinterpret_cast<type>(loader("gl" #name, user)); \
  if (name == nullptr) return "gl" #name;
  GRADER_GL_FUNCTIONS(GRADER_GL_LOAD)
#undef GRADER_GL_LOAD
  return nullptr;
}

}  // namespace grader::engine
