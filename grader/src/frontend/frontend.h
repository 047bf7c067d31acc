// The front end: glslang compiles each stage in the task's GLSL (330 core unless the task says
// another version or 300 es) before the driver sees it, turns its messages into diagnostics placed in the student's files, and reflects the
// linked program's interface. It never resolves #include.
#pragma once

#include <string>
#include <vector>

#include "grader/finding.h"
#include "grader/task.h"

namespace grader::frontend {

struct ShaderFile {
  std::string name;  // as shown to the student, e.g. "phong_frag.glsl"
  std::string text;
};

struct Variable {
  std::string name;    // a struct member "mat.kd", an element of an array of structs "lights[1].position"
  std::string type;    // GLSL spelling: "vec3", "mat4", ...
  int location = -1;   // an attribute's layout(location = N), when it has one
  int array_size = 1;  // a uniform array's elements
  std::string initializer{};  // a uniform's initializer as written ("vec3(1.0, 0.0, 0.0)"); empty: none
};

// Whether a GLSL name a task declares refers to the reflected `uniform`: its name, or, for
// "name[i]", element i of the array `name`.
bool is_named(const Variable& uniform, const std::string& name);
// The reflected uniform a declared name refers to; nullptr when the program has none.
const Variable* find_uniform(const std::vector<Variable>& uniforms, const std::string& name);

struct Analysis {
  bool vertex_compiled = false;
  bool fragment_compiled = false;
  bool linked = false;
  std::vector<Diagnostic> diagnostics;
  std::vector<Variable> uniforms;    // active uniforms (either stage)
  std::vector<Variable> attributes;  // active vertex-stage inputs
  std::vector<Variable> outputs;     // fragment-stage outputs
  std::vector<Variable> varyings;    // vertex-stage outputs the fragment stage reads (not gl_*)
  int varying_components = 0;        // the floats they hold (a vec3 3, a mat3 9, an array each element's)
};

// `glsl`: the version and profile every file must name in its #version line.
Analysis analyze(const ShaderFile& vertex, const ShaderFile& fragment, const spec::GlslVersion& glsl = {});

// glslang's one set-up per process; every use of glslang calls it first.
void init_glslang();

// `text` with every `#line` directive left out of its line (the line stays, empty). `#line N`
// makes a compiler number the lines after it from N, so its messages would name lines the file
// does not have (even past 2^31, or through a macro, or inside `#if 0`); the grader compiles
// what a student wrote without them, so that every line in a message is the file's own line.
// Only __LINE__ could tell the difference.
std::string without_line_directives(const std::string& text);

// Parses a driver's info log (Mesa "0:6(2): error: ...", NVIDIA "0(6) : error C1008: ...")
// into diagnostics for `file`.
std::vector<Diagnostic> parse_driver_log(const std::string& log, const std::string& stage,
                                         const std::string& file);

// glslang places a syntax error on a line only; the driver, given the same file, often names
// the column too. Each glslang diagnostic without a column takes the column of the driver's
// first diagnostic on the same stage and line.
// With the files, a column inside a line's indentation (Mesa counts columns after its
// preprocessor has shrunk it) becomes the line's first mark.
void take_driver_columns(std::vector<Diagnostic>& diagnostics, const std::vector<Diagnostic>& driver,
                         const ShaderFile* vertex = nullptr, const ShaderFile* fragment = nullptr);

}  // namespace grader::frontend
