// Findings and diagnostics: what the report tells a person. Plain data produced by the front
// end and the judge, written by the report writers.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace grader {

enum class Severity { error, warning, info };
const char* severity_name(Severity severity);

// A judged term's state, from the judge to the report writers, which alone turn it into text
// (report::term_status_name).
enum class TermStatus { ok, wrong, untested };

// A message from a compiler or linker, placed in the student's file.
struct Diagnostic {
  std::string stage;  // "vertex", "fragment" or "link"
  std::string file;
  int line = 0;
  int column = 0;
  Severity severity = Severity::error;
  std::string message;
  std::string source;  // "glslang", "driver", or "grader" (the course's own rules: #version, file checks)
};

struct Finding {
  Severity severity = Severity::error;
  std::string term;  // "ambient", ..., "geometry"; empty when no single term is to blame
  std::string code;  // stable, e.g. "diffuse.negative"
  std::string message;
  std::string hint;
  std::string scene;                        // "scene/light"; empty when not about one render
  std::optional<std::array<int, 2>> pixel;  // x, y from the top left
  std::optional<std::array<float, 3>> expected;
  std::optional<std::array<float, 3>> actual;
  // The tolerance at `pixel`, per channel: the threshold it broke (the absolute allowance plus
  // the sensitivity there), when the finding is about a pixel beyond tolerance.
  std::optional<float> tolerance;
  // Set when a library mistake explains the submission: its code, and the share of the
  // compared pixels on which the two agree (within tolerance) where they agree least.
  std::string mistake;
  double agreement = 0;
};

}  // namespace grader
