#include "frontend/interface.h"

#include <algorithm>
#include <optional>

#include "core/edit_distance.h"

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

// How a person reads an attribute binding: its name, or "the attribute at location 0".
std::string attribute_words(const spec::AttributeBinding& b) {
  return b.location >= 0 ? "the attribute at location " + std::to_string(b.location)
                         : "the attribute " + b.name;
}

// Whether the task's binding feeds this attribute: at its location, or by its name.
bool binds(const spec::AttributeBinding& b, const Variable& a) {
  return b.location >= 0 ? a.location == b.location : a.name == b.name;
}

const Variable* find_attribute(const Analysis& analysis, const spec::AttributeBinding& b) {
  for (const Variable& a : analysis.attributes)
    if (binds(b, a)) return &a;
  return nullptr;
}

// "Did you mean 'uAmbientColor'? ": the one declared name one or two edits from `name` (a
// slip of the keyboard: uAmbiantColor, aTexCoords), or nothing when there is none or several.
// The one name of `declared` one or two edits from `name` (none for a short name, or a tie).
std::string nearest_name(const std::string& name, const std::vector<std::string>& declared) {
  if (name.size() < 4) return "";
  std::string best;
  std::size_t best_distance = 3, ties = 0;
  for (const std::string& d : declared) {
    if (d.empty() || d == name) continue;
    const std::size_t distance = edit_distance(name, d);
    if (distance < best_distance) {
      best = d;
      best_distance = distance;
      ties = 0;
    } else if (distance == best_distance && d != best) {
      ++ties;
    }
  }
  return ties > 0 ? "" : best;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& declared) {
  const std::string best = nearest_name(name, declared);
  return best.empty() ? "" : "Did you mean '" + best + "'? ";
}

// The GLSL types an attribute may be declared as: what the grader gives, or a vec4 (GL fills
// the components it does not give: w = 1 for a position, 0 for a normal and the rest).
bool attribute_type_fits(spec::Attribute kind, const std::string& type) {
  if (kind == spec::Attribute::texcoord) return type == "vec2" || type == "vec3" || type == "vec4";
  return type == "vec3" || type == "vec4";
}

void check_attributes(const Analysis& analysis, const spec::Task& task, InterfaceCheck& check) {
  // Attributes: the grader feeds the position and the normal the task declares, and texture
  // coordinates and tangents where it declares them.
  const spec::AttributeBinding& position = task.interface.position;
  if (find_attribute(analysis, position) == nullptr)
    refuse(check, Rule::interface_no_position,
           "The vertex shader never reads " + attribute_words(position) +
               ", so the grader cannot place the object on screen.",
           position.location >= 0
               ? "Declare 'layout(location = " + std::to_string(position.location) +
                     ") in vec3 ...;' and use it to compute gl_Position."
               : "Declare 'in vec3 " + position.name + ";' and use it to compute gl_Position.");
  const std::vector<spec::Attribute> declared = task.interface.declared_attributes();
  std::string fed;  // "aPosition, aNormal and aTexCoord", "the attributes at locations 0 and 1"
  for (std::size_t i = 0; i < declared.size(); ++i) {
    const spec::AttributeBinding& b = task.interface.attribute(declared[i]);
    fed += (i == 0 ? "" : i + 1 == declared.size() ? " and " : ", ") +
           (b.location >= 0 ? "the attribute at location " + std::to_string(b.location) : b.name);
  }
  for (const Variable& attribute : analysis.attributes) {
    std::optional<spec::Attribute> kind;
    for (spec::Attribute a : declared)
      if (binds(task.interface.attribute(a), attribute)) {
        kind = a;
        break;
      }
    if (!kind) {
      std::vector<std::string> names;
      for (spec::Attribute a : declared) names.push_back(task.interface.attribute(a).name);
      refuse(check, Rule::interface_unknown_attribute,
             "The vertex shader reads the attribute '" + attribute.name + "', which this task does not declare.",
             did_you_mean(attribute.name, names) + "The grader feeds " + fed +
                 "; compute anything else from them or from the uniforms.");
    } else if (!attribute_type_fits(*kind, attribute.type)) {
      const std::string given = *kind == spec::Attribute::texcoord ? "vec2" : "vec3";
      refuse(check, Rule::interface_attribute_type,
             "The attribute '" + attribute.name + "' is declared as " + attribute.type + ", but the grader gives a " +
                 given + ".",
             "Declare it as 'in " + given + " " + attribute.name + ";'.");
    }
  }
}

void check_color_output(const Analysis& analysis, const spec::Task& task, InterfaceCheck& check) {
  // The colour output: the one the task names, else the only one.
  std::vector<const Variable*> colours;
  for (const Variable& out : analysis.outputs) colours.push_back(&out);
  const std::string& declared = task.interface.output;
  if (colours.empty()) {
    refuse(check, Rule::interface_no_color_output,
           "The fragment shader writes no colour output, so nothing can be seen.",
           "Declare 'out vec4 " + (declared.empty() ? std::string("fragColor") : declared) +
               ";' and assign the final colour to it.");
    return;
  }
  const Variable* colour = colours.front();
  if (!declared.empty()) {
    auto named =
        std::find_if(colours.begin(), colours.end(), [&](const Variable* v) { return v->name == declared; });
    if (named == colours.end()) {
      refuse(check, Rule::interface_no_color_output,
             "The fragment shader has no output named '" + declared +
                 "', which is where the course reads the colour.",
             "Declare 'out vec4 " + declared + ";' and assign the final colour to it.");
      return;
    }
    colour = *named;
  }
  if (colour->type != "vec4" && colour->type != "vec3")
    refuse(check, Rule::interface_color_output_type,
           "The colour output '" + colour->name + "' is a " + colour->type + ", not a vec4.",
           "Declare it as 'out vec4 " + colour->name + ";' and write alpha 1.");
  check.color_output = colour->name;
  if (colours.size() > 1)
    check.findings.push_back(interface_finding(Severity::warning, std::nullopt,
                                               Rule::interface_several_outputs,
                                               "The fragment shader has " + std::to_string(colours.size()) +
                                                   " outputs; the grader reads only '" + colour->name + "'.",
                                               "Keep a single 'out vec4' for the colour."));
}

// Two of the names the task gives, for a hint: its diffuse coefficient and its light's
// direction ("uKd, uLightDirection, ..."), or the first two it declares.
std::string some_declared_names(const spec::Task& task) {
  std::vector<std::string> names;
  for (spec::Role role : {spec::Role::kd, spec::Role::light_direction})
    if (const spec::UniformBinding* b = task.interface.find(role)) names.push_back(b->name);
  for (const spec::UniformBinding& b : task.interface.uniforms)
    if (names.size() < 2 && std::find(names.begin(), names.end(), b.name) == names.end())
      names.push_back(b.name);
  std::string out;
  for (const std::string& name : names) out += name + ", ";
  return out + "...";
}

void check_uniforms(const Analysis& analysis, const spec::Task& task, InterfaceCheck& check) {
  // Uniforms: a declared one must have its role's type; one the task does not declare is never set.
  for (const Variable& uniform : analysis.uniforms) {
    const spec::UniformBinding* declared = nullptr;
    for (const spec::UniformBinding& b : task.interface.uniforms)
      if (is_named(uniform, b.name)) {
        declared = &b;
        break;
      }
    if (declared == nullptr) {
      // One the task fixes ([interface.fixed]): set, and of the type its value is for (an int
      // and a bool are set alike).
      const auto fixed = std::find_if(task.interface.fixed.begin(), task.interface.fixed.end(),
                                      [&](const spec::FixedUniform& f) { return f.name == uniform.name; });
      if (fixed != task.interface.fixed.end()) {
        const std::string type = spec::fixed_type(*fixed);
        const bool integral = (type == "int" || type == "bool") && (uniform.type == "int" || uniform.type == "bool");
        if (uniform.type != type && !integral)
          refuse(check, Rule::interface_uniform_type,
                 "The uniform '" + uniform.name + "' is declared as " + uniform.type + ", but the task sets it to " +
                     (type == "int" ? "an " : "a ") + type + ".",
                 "Declare it as 'uniform " + type + " " + uniform.name + ";'.");
        continue;
      }
      std::vector<std::string> names;
      for (const spec::FixedUniform& f : task.interface.fixed) names.push_back(f.name);
      for (const spec::UniformBinding& b : task.interface.uniforms) names.push_back(b.name);
      const std::string meant = did_you_mean(uniform.name, names);
      check.unset.push_back({uniform.name, nearest_name(uniform.name, names), uniform.initializer.empty()});
      // One declared with an initializer keeps that value (GL sets it when the program links).
      const std::string stays = uniform.initializer.empty()
                                    ? "so it stays zero"
                                    : "so it keeps the value it is declared with, " + uniform.initializer;
      check.findings.push_back(interface_finding(
          Severity::warning, std::nullopt, Rule::interface_unknown_uniform,
          "The uniform '" + uniform.name + "' is not one the grader sets, " + stays + ".",
          meant + "Use the framework's uniforms (" + some_declared_names(task) + ") or a constant."));
      continue;
    }
    const char* type = spec::role_info(declared->role).type;
    const bool scalar_of_colour = uniform.type == "float" && type != std::string("float") &&
                                  !spec::check_grey(task, declared->role);
    if (!spec::role_accepts(declared->role, uniform.type) || scalar_of_colour)
      refuse(check, Rule::interface_uniform_type,
             "The uniform '" + uniform.name + "' is declared as " + uniform.type +
                 ", but the framework gives a " + type + ".",
             uniform.name.find_first_of(".[") == std::string::npos
                 ? std::string("Declare it as 'uniform ") + type + " " + uniform.name + ";'."
                 : std::string("Declare '") + uniform.name + "' as a " + type + " in its struct.");
  }
}

void check_required_uniforms(const Analysis& analysis, const spec::Task& task, InterfaceCheck& check) {
  // Required uniforms that the program ignores: a finding, the renders decide the verdict.
  for (const std::string& name : task.interface.required_uniforms) {
    if (find_uniform(analysis.uniforms, name) != nullptr) continue;
    const spec::UniformBinding* declared = task.interface.find_name(name);
    std::optional<spec::Term> term = declared ? spec::role_info(declared->role).term : std::nullopt;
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
  check_attributes(analysis, task, check);
  check_color_output(analysis, task, check);
  check_uniforms(analysis, task, check);
  check_required_uniforms(analysis, task, check);
  return check;
}

}  // namespace grader::frontend
