// Findings and diagnostics: what the report tells a person. Plain data produced by the front
// end and the judge, written by the report writers.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "grader/problem.h"
#include "grader/task.h"

namespace grader {

enum class Severity { error, warning, info };
const char* severity_name(Severity severity);

// A judged term's state, from the judge to the report writers, which alone turn it into text
// (report::term_status_name).
enum class TermStatus { ok, wrong, untested };

// How a judged term is off in one setup where it was judged: the figures partial credit is made
// of (docs/judging.md section 9), from the judge to the report.
struct SetupFigures {
  spec::SetupName setup;
  bool wrong = false;  // false: right there (or wrong only beside a term wrong alone elsewhere)
  // Off there in a way no figure of the term alone measures, so the setup loses everything:
  // NaN or Inf, no light where the reference has some, or wrong only beside another term.
  bool lost = false;
  // The failing pixels over the pixels where the reference shows the term (over the compared
  // pixels when it shows nowhere), at most 1; and their mean relative error (largest channel).
  double share = 0;
  double error = 0;
  bool dark = false;  // the submission's render of the term shows no light there, right or wrong
};

// A message from a compiler or linker, placed in the student's file.
struct Diagnostic {
  std::string stage;  // "vertex", "fragment" or "link"
  SourceLoc where;    // the file as the student knows it; no file for the link stage
  Severity severity = Severity::error;
  std::string message;
  std::string source;  // "glslang", "driver", or "grader" (the course's own rules: #version, file checks)
};

// How a judged term is wrong: the second half of its finding's code ("diffuse.negative").
enum class TermFault {
  wrong,            // differs from the reference
  negative,         // negative somewhere (displays black, adds darkness to the sum)
  nan,              // NaN or Inf pixels
  missing,          // no light where the reference has some
  unexpected,       // light where the reference has none
  hidden_negative,  // right alone, but negative where it should be zero: shows in a pair
  wrong_together,   // right alone, wrong only beside another term (it uses that term's uniforms)
  not_switched,     // stays on when its own uniforms switch it off: it shows in the render of
                    // the term no uniform switches (a strength held in the shader)
  misplaced,        // geometry: the object is not where it should be
  chosen,           // right, with a strength the student picks ([interface] free): a note, not an error
};

// The grader's own findings, about no single term's verdict.
enum class Rule {
  light_uncontrolled,  // light that no uniform controls
  combined_wrong,      // every term right alone, their sum wrong
  output_images,       // the pictures could not be written
  submission_timeout,
  submission_crash,
  interface_no_position,
  interface_no_color_output,
  interface_color_output_type,
  interface_several_outputs,
  interface_attribute_type,
  interface_unknown_attribute,
  interface_unknown_uniform,
  interface_uniform_type,
  interface_uniform_unused,
  interface_too_many_varyings,
};

// A term's verdict: "<term>.<fault>".
struct TermFaultCode {
  spec::Term term = spec::Term::geometry;
  TermFault fault = TermFault::wrong;
  friend bool operator==(const TermFaultCode&, const TermFaultCode&) = default;
};
// A library mistake's code, as its mistake.toml spells it.
struct MistakeCode {
  std::string code;
  friend bool operator==(const MistakeCode&, const MistakeCode&) = default;
};
// What a finding is, as a value; report::code_name spells it, stable across versions
// (docs/report.md section 4).
using FindingCode = std::variant<TermFaultCode, Rule, MistakeCode>;

struct Finding {
  Severity severity = Severity::error;
  std::optional<spec::Term> term;  // none when no single term is to blame
  FindingCode code;                // every finding sets it
  std::string message;
  std::string hint;
  spec::SetupName scene;                    // empty when not about one render
  std::optional<std::array<int, 2>> pixel;  // x, y from the top left
  std::optional<std::array<float, 3>> expected;
  std::optional<std::array<float, 3>> actual;
  // The tolerance at `pixel`, per channel: the threshold it broke (the absolute allowance plus
  // the sensitivity there), when the finding is about a pixel beyond tolerance.
  std::optional<float> tolerance;
  // When a library mistake explains the submission (the code is its MistakeCode): the share of
  // the compared pixels on which the two agree (within tolerance) where they agree least.
  double agreement = 0;
  // When that mistake has a parameter (a family of mistakes): its name and the value that
  // explains the submission, as GLSL spells it; empty otherwise.
  std::string mistake_parameter;
  std::string mistake_value;
};

// The library mistake that explains a finding, or null when none does.
inline const MistakeCode* explaining_mistake(const Finding& finding) {
  return std::get_if<MistakeCode>(&finding.code);
}

}  // namespace grader
