#include "frontend/interface.h"

#include <algorithm>

#include "spec/contract.h"

namespace grader::frontend {
namespace {

Finding interface_finding(Severity severity, std::optional<spec::Term> term, Rule code, std::string message,
                          std::string hint) {
  Finding f;
  f.severity = severity;
  f.term = term;
  f.code = code;
  f.message = std::move(message);
  f.hint = std::move(hint);
  return f;
}

const Variable* find(const std::vector<Variable>& list, const std::string& name) {
  auto it = std::find_if(list.begin(), list.end(), [&](const Variable& v) { return v.name == name; });
  return it == list.end() ? nullptr : &*it;
}

// The components between the stages that GLSL 3.30 guarantees: GL_MAX_VARYING_COMPONENTS is at
// least 60.
constexpr int kMaxVaryingComponents = 60;

// An error the grader cannot drive past: the submission is an interface_error.
void refuse(InterfaceCheck& check, Rule code, std::string message, std::string hint) {
  check.drivable = false;
  check.findings.push_back(
      interface_finding(Severity::error, std::nullopt, code, std::move(message), std::move(hint)));
}

void check_varyings(const Analysis& analysis, InterfaceCheck& check) {
  // What the vertex shader passes to the fragment shader must fit what every GLSL 3.30 driver
  // takes (GL_MAX_VARYING_COMPONENTS is at least 60). Beyond that one driver refuses the
  // program with a page of errors, another crashes on it (Mesa has); the course's lighting
  // needs a handful. The same answer on every driver.
  if (analysis.varying_components > kMaxVaryingComponents) {
    std::string names;
    for (std::size_t i = 0; i < analysis.varyings.size() && i < 4; ++i)
      names += (i ? ", " : "") + analysis.varyings[i].name;
    if (analysis.varyings.size() > 4) names += ", ...";
    refuse(check, Rule::interface_too_many_varyings,
           "The vertex shader passes " + std::to_string(analysis.varying_components) +
               " numbers to the fragment shader (" + names + "), more than the " +
               std::to_string(kMaxVaryingComponents) +
               " that GLSL 3.30 promises (GL_MAX_VARYING_COMPONENTS); a GL driver may refuse such a "
               "program or crash on it.",
           "Pass only what the fragment shader needs, such as the view-space position and normal, and "
           "compute the rest per fragment.");
  }
}

void check_attributes(const Analysis& analysis, InterfaceCheck& check) {
  // Attributes: the grader feeds aPosition and aNormal, as vec3.
  const Variable* position = find(analysis.attributes, "aPosition");
  if (position == nullptr)
    refuse(check, Rule::interface_no_position,
           "The vertex shader never reads the attribute aPosition, so the grader cannot place the "
           "object on screen.",
           "Declare 'in vec3 aPosition;' and use it to compute gl_Position.");
  for (const Variable& attribute : analysis.attributes) {
    const bool known = attribute.name == "aPosition" || attribute.name == "aNormal";
    if (!known) {
      refuse(check, Rule::interface_unknown_attribute,
             "The vertex shader reads the attribute '" + attribute.name +
                 "', which the course framework does not provide.",
             "Only aPosition and aNormal are given; compute anything else from them or from the "
             "uniforms.");
    } else if (attribute.type != "vec3" && attribute.type != "vec4") {
      refuse(check, Rule::interface_attribute_type,
             "The attribute '" + attribute.name + "' is declared as " + attribute.type +
                 ", but the framework gives a vec3.",
             "Declare it as 'in vec3 " + attribute.name + ";'.");
    }
  }
}

void check_color_output(const Analysis& analysis, InterfaceCheck& check) {
  // The colour output.
  std::vector<const Variable*> colours;
  for (const Variable& out : analysis.outputs) colours.push_back(&out);
  if (colours.empty()) {
    refuse(check, Rule::interface_no_color_output,
           "The fragment shader writes no colour output, so nothing can be seen.",
           "Declare 'out vec4 fragColor;' and assign the final colour to it.");
  } else {
    const Variable* colour = colours.front();
    if (colour->type != "vec4" && colour->type != "vec3")
      refuse(check, Rule::interface_color_output_type,
             "The colour output '" + colour->name + "' is a " + colour->type + ", not a vec4.",
             "Declare it as 'out vec4 " + colour->name + ";' and write alpha 1.");
    check.color_output = colour->name;
    if (colours.size() > 1)
      check.findings.push_back(
          interface_finding(Severity::warning, std::nullopt, Rule::interface_several_outputs,
                            "The fragment shader has " + std::to_string(colours.size()) +
                                " outputs; the grader reads only '" + colour->name + "'.",
                            "Keep a single 'out vec4' for the colour."));
  }
}

void check_uniforms(const Analysis& analysis, InterfaceCheck& check) {
  // Uniforms: known names must have the contract's type; unknown ones are never set.
  for (const Variable& uniform : analysis.uniforms) {
    const spec::ContractUniform* known = spec::find_contract_uniform(uniform.name);
    if (known == nullptr) {
      check.findings.push_back(interface_finding(
          Severity::warning, std::nullopt, Rule::interface_unknown_uniform,
          "The uniform '" + uniform.name + "' is not one the grader sets, so it stays zero.",
          "Use the framework's uniforms (uKd, uLightDirection, ...) or a constant."));
    } else if (uniform.type != known->type) {
      refuse(check, Rule::interface_uniform_type,
             "The uniform '" + uniform.name + "' is declared as " + uniform.type +
                 ", but the framework gives a " + known->type + ".",
             std::string("Declare it as 'uniform ") + known->type + " " + uniform.name + ";'.");
    }
  }
}

void check_required_uniforms(const Analysis& analysis, const spec::Task& task, InterfaceCheck& check) {
  // Required uniforms that the program ignores: a finding, the renders decide the verdict.
  for (const std::string& name : task.required_uniforms) {
    if (find(analysis.uniforms, name) != nullptr) continue;
    const spec::ContractUniform* known = spec::find_contract_uniform(name);
    std::optional<spec::Term> term = known ? known->term : std::nullopt;
    if (term && task.judged(*term) == nullptr) term.reset();
    check.findings.push_back(
        interface_finding(Severity::warning, term, Rule::interface_uniform_unused,
                          "Your shaders never use the uniform '" + name +
                              "', so they cannot follow the scene's settings for it.",
                          "Use '" + name +
                              "' instead of a fixed value; if it is declared, check that its value "
                              "reaches the colour you write."));
  }
}

}  // namespace

InterfaceCheck check_interface(const Analysis& analysis, const spec::Task& task) {
  InterfaceCheck check;
  check_varyings(analysis, check);
  check_attributes(analysis, check);
  check_color_output(analysis, check);
  check_uniforms(analysis, check);
  check_required_uniforms(analysis, task, check);
  return check;
}

}  // namespace grader::frontend
