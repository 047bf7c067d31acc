#include "report/names.h"

namespace grader {

// Declared in grader/grader.h, the public API; spelled here with the report's other words.
const char* verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::pass:
      return "pass";
    case Verdict::fail:
      return "fail";
    case Verdict::compile_error:
      return "compile_error";
    case Verdict::link_error:
      return "link_error";
    case Verdict::missing_file:
      return "missing_file";
    case Verdict::interface_error:
      return "interface_error";
    case Verdict::timeout:
      return "timeout";
    case Verdict::crash:
      return "crash";
  }
  return "?";
}

}  // namespace grader

namespace grader::report {

const char* term_status_name(TermStatus status) {
  switch (status) {
    case TermStatus::ok:
      return "ok";
    case TermStatus::wrong:
      return "wrong";
    case TermStatus::untested:
      break;
  }
  return "untested";
}

const char* fault_name(TermFault fault) {
  switch (fault) {
    case TermFault::wrong:
      return "wrong";
    case TermFault::negative:
      return "negative";
    case TermFault::nan:
      return "nan";
    case TermFault::missing:
      return "missing";
    case TermFault::unexpected:
      return "unexpected";
    case TermFault::hidden_negative:
      return "hidden_negative";
    case TermFault::wrong_together:
      return "wrong_together";
    case TermFault::not_switched:
      return "not_switched";
    case TermFault::misplaced:
      return "misplaced";
    case TermFault::chosen:
      return "chosen";
  }
  return "wrong";
}

const char* rule_name(Rule rule) {
  switch (rule) {
    case Rule::light_uncontrolled:
      return "light.uncontrolled";
    case Rule::combined_wrong:
      return "combined.wrong";
    case Rule::output_images:
      return "output.images";
    case Rule::submission_timeout:
      return "submission.timeout";
    case Rule::submission_crash:
      return "submission.crash";
    case Rule::interface_no_position:
      return "interface.no_position";
    case Rule::interface_no_color_output:
      return "interface.no_color_output";
    case Rule::interface_color_output_type:
      return "interface.color_output_type";
    case Rule::interface_several_outputs:
      return "interface.several_outputs";
    case Rule::interface_attribute_type:
      return "interface.attribute_type";
    case Rule::interface_unknown_attribute:
      return "interface.unknown_attribute";
    case Rule::interface_unknown_uniform:
      return "interface.unknown_uniform";
    case Rule::interface_uniform_type:
      return "interface.uniform_type";
    case Rule::interface_uniform_unused:
      return "interface.uniform_unused";
    case Rule::interface_too_many_varyings:
      return "interface.too_many_varyings";
  }
  return "?";
}

std::string code_name(const FindingCode& code) {
  if (const auto* term = std::get_if<TermFaultCode>(&code)) {
    std::string out = spec::term_name(term->term);
    out += '.';
    out += fault_name(term->fault);
    return out;
  }
  if (const auto* rule = std::get_if<Rule>(&code)) return rule_name(*rule);
  return std::get<MistakeCode>(code).code;
}

namespace {
constexpr Verdict kVerdicts[] = {
    Verdict::pass,    Verdict::fail, Verdict::missing_file, Verdict::compile_error, Verdict::link_error, Verdict::interface_error,
    Verdict::timeout, Verdict::crash};
}  // namespace

std::optional<Verdict> parse_verdict(const std::string& name) {
  for (Verdict verdict : kVerdicts)
    if (name == verdict_name(verdict)) return verdict;
  return std::nullopt;
}

std::string verdict_names() {
  std::string out;
  for (Verdict verdict : kVerdicts) {
    if (!out.empty()) out += ", ";
    out += verdict_name(verdict);
  }
  return out;
}

std::string diagnostic_place(const Diagnostic& d, const std::string& file) {
  std::string place = file;
  if (d.where.line > 0) place += ':' + std::to_string(d.where.line);
  if (d.where.line > 0 && d.where.column > 0) place += ':' + std::to_string(d.where.column);
  return place;
}

namespace {

std::string fault_sentence(spec::Term term, TermFault fault) {
  const std::string t = spec::term_name(term);
  switch (fault) {
    case TermFault::wrong:
      return "The " + t + " term differs from the expected one.";
    case TermFault::negative:
      return "The " + t + " light goes below zero: a clamp at zero is missing.";
    case TermFault::nan:
      return "The " + t + " term gives NaN or infinity.";
    case TermFault::missing:
      return "There is no " + t + " light where there should be some.";
    case TermFault::unexpected:
      return "There is " + t + " light where there should be none.";
    case TermFault::hidden_negative:
      return "The " + t + " term goes below zero where another term hides it.";
    case TermFault::wrong_together:
      return "The " + t + " term looks right alone but is wrong together with another term.";
    case TermFault::not_switched:
      return "The " + t + " term does not follow its own uniforms: it stays on when they are zero.";
    case TermFault::misplaced:
      return "The object is not where it should be on screen.";
    case TermFault::chosen:
      return "The " + t + " term is right, with a strength of the student's choice.";
  }
  return "";
}

const char* rule_sentence(Rule rule) {
  switch (rule) {
    case Rule::light_uncontrolled:
      return "Light shows that no uniform controls: a constant colour is added.";
    case Rule::combined_wrong:
      return "Every term looks right alone, but the whole picture is wrong.";
    case Rule::output_images:
      return "The pictures of the report could not be written.";
    case Rule::submission_timeout:
      return "Grading took too long: a loop that does not end, or runs very long.";
    case Rule::submission_crash:
      return "The shaders crashed the shader compiler or the driver.";
    case Rule::interface_no_position:
      return "The vertex shader never writes gl_Position.";
    case Rule::interface_no_color_output:
      return "The fragment shader has no colour output.";
    case Rule::interface_color_output_type:
      return "The fragment shader's colour output has a type the grader cannot read.";
    case Rule::interface_several_outputs:
      return "The fragment shader has more than one output.";
    case Rule::interface_attribute_type:
      return "A vertex attribute is declared with another type than the framework gives it.";
    case Rule::interface_unknown_attribute:
      return "A vertex attribute is one the task does not declare.";
    case Rule::interface_unknown_uniform:
      return "A uniform is one the grader does not set.";
    case Rule::interface_uniform_type:
      return "A uniform is declared with another type than the grader sets.";
    case Rule::interface_uniform_unused:
      return "A uniform the task requires is not used.";
    case Rule::interface_too_many_varyings:
      return "The shaders pass more values between the stages than the hardware allows.";
  }
  return "";
}

}  // namespace

FindingCode parse_code(const std::string& name) {
  for (int r = 0; r <= static_cast<int>(Rule::interface_too_many_varyings); ++r)
    if (name == rule_name(static_cast<Rule>(r))) return static_cast<Rule>(r);
  if (const std::size_t dot = name.find('.'); dot != std::string::npos)
    if (const std::optional<spec::Term> term = spec::parse_term(name.substr(0, dot)))
      for (int f = 0; f <= static_cast<int>(TermFault::misplaced); ++f)
        if (name.compare(dot + 1, std::string::npos, fault_name(static_cast<TermFault>(f))) == 0)
          return TermFaultCode{*term, static_cast<TermFault>(f)};
  return MistakeCode{name};
}

std::string code_sentence(const FindingCode& code) {
  if (const auto* rule = std::get_if<Rule>(&code)) return rule_sentence(*rule);
  if (const auto* term = std::get_if<TermFaultCode>(&code)) return fault_sentence(term->term, term->fault);
  return "";
}

std::optional<spec::SetupName> parse_setup_label(const std::string& label) {
  const std::size_t slash = label.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == label.size()) return std::nullopt;
  return spec::SetupName{label.substr(0, slash), label.substr(slash + 1)};
}

}  // namespace grader::report
