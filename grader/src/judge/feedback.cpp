// What a student reads about a wrong term: what is wrong, where, and what to try.
#include <cmath>
#include <cstdio>

#include "judge/judge.h"

namespace grader::judge {
namespace {

using spec::Term;

std::string percent(double fraction) {
  char text[32];
  if (fraction >= 0.1)
    std::snprintf(text, sizeof text, "%.0f%%", fraction * 100);
  else
    std::snprintf(text, sizeof text, "%.1f%%", fraction * 100);
  return text;
}

using spec::Role;

// The GLSL name the task gives a role (light 0's, written with [i] when the name indexes an
// array of lights), or how a person would say it when the task gives none.
std::string spelled(const spec::Task& task, Role role, const char* otherwise) {
  const spec::UniformBinding* b = task.interface.find(role);
  if (b == nullptr) return otherwise;
  std::string name = b->name;
  if (spec::role_info(role).per_light && task.interface.light_slots > 1)
    if (const std::size_t at = name.find("[0]"); at != std::string::npos) name.replace(at, 3, "[i]");
  return name;
}

// A term's light intensity: its own, or the one light colour.
std::string intensity(const spec::Task& task, Role own, const char* otherwise) {
  return task.interface.shared_light_colour() ? spelled(task, Role::light_colour, "the light's colour")
                                              : spelled(task, own, otherwise);
}

}  // namespace

namespace {

// A term's coefficient in a product: its uniform; a constant of the shader by its value (left out
// when it is 1, as the lecture's diffuse term has none); else how a person says it.
// The value of a material's role the reference holds in its shader ([interface] constants, the
// same in every scene), when it is one number (grey); none otherwise.
std::optional<float> held_value(const spec::Task& task, Role role) {
  if (!task.interface.constant(role) || task.scenes.empty()) return std::nullopt;
  const std::optional<glm::vec3> v = spec::material_value(task.scenes.front().material, role);
  if (!v || v->x != v->y || v->y != v->z) return std::nullopt;
  return v->x;
}

std::string coefficient(const spec::Task& task, Role role, const char* otherwise) {
  if (const std::optional<float> held = held_value(task, role)) {
    if (*held == 1.0f) return "";
    char text[32];
    std::snprintf(text, sizeof text, "%g * ", static_cast<double>(*held));
    return text;
  }
  return spelled(task, role, otherwise) + " * ";
}

// The specular exponent: its uniform, or the value the assignment fixes in the shader.
std::string exponent(const spec::Task& task) {
  if (const std::optional<float> held = held_value(task, Role::shininess)) {
    char text[48];
    std::snprintf(text, sizeof text, "%g", static_cast<double>(*held));
    return std::string(text) + " (the exponent the assignment fixes)";
  }
  return spelled(task, Role::shininess, "the exponent");
}

}  // namespace

std::string term_product(const spec::Task& task, Term term) {
  switch (term) {
    case Term::ambient:
      return coefficient(task, Role::ka, "the ambient coefficient") +
             intensity(task, Role::light_ambient, "the light's ambient intensity");
    case Term::diffuse:
      return coefficient(task, Role::kd, "the diffuse coefficient") +
             intensity(task, Role::light_diffuse, "the light's diffuse intensity");
    case Term::specular:
      return coefficient(task, Role::ks, "the specular coefficient") +
             intensity(task, Role::light_specular, "the light's specular intensity");
    case Term::emission:
      return spelled(task, Role::ke, "the emission colour");
    case Term::geometry:
      break;
  }
  return "";
}

namespace {

// How each term is built, as the lecture writes it, in the task's names.
std::string recipe(const spec::Task& task, Term term) {
  const bool several = task.interface.light_slots > 1;
  const std::string over_lights = several ? ", summed over the lights" : "";
  const std::string faded = task.model.attenuation ? " times the light's attenuation" : "";
  const bool world = task.interface.space == spec::Space::world;
  const std::string view_vector =
      world ? "v = normalize(" + spelled(task, Role::camera_position, "the camera position") + " - p)"
            : "v = normalize(-p)";
  // The lecture's object colour multiplies the sum of the terms.
  const std::string times_colour =
      task.interface.find(Role::object_colour)
          ? "; the sum of the terms is multiplied by " + spelled(task, Role::object_colour, "the object's colour")
          : "";
  switch (term) {
    case Term::ambient:
      return "ambient = " + term_product(task, Term::ambient) + over_lights + times_colour + ".";
    case Term::diffuse:
      if (task.model.headlight)
        return "colour = mix(" + spelled(task, Role::kd, "kd") + " / 4.0, " + spelled(task, Role::kd, "kd") +
               ", abs(dot(n, v))), with n the normalized normal and v the unit vector towards the camera.";
      return "diffuse = " + term_product(task, Term::diffuse) + " * max(dot(n, l), 0.0)" + faded +
             over_lights + ", with n the normalized " + (world ? "world" : "view") +
             "-space normal and l the unit vector towards the light" + times_colour + ".";
    case Term::specular: {
      const bool blinn = task.model.highlight == spec::Highlight::blinn;
      return "specular = " + term_product(task, Term::specular) + " * pow(max(dot(" +
             (blinn ? "n, h" : "r, v") + "), 0.0), " + exponent(task) + ")" +
             faded + (task.model.highlight_gated ? " where dot(n, l) > 0" : "") + over_lights + ", with " +
             (blinn ? "h = normalize(l + v)" : "r = reflect(-l, n)") + " and " + view_vector + times_colour + ".";
    }
    case Term::emission:
      return "emission = " + term_product(task, Term::emission) + ", added as it is.";
    case Term::geometry: {
      const spec::AttributeBinding& position = task.interface.position;
      const std::string attribute = position.location >= 0 ? "the position attribute" : position.name;
      const std::string matrices = task.interface.find(Role::model_view)
                                       ? spelled(task, Role::model_view, "the model-view matrix")
                                       : spelled(task, Role::view, "the view matrix") + " * " +
                                             spelled(task, Role::model, "the model matrix");
      return "gl_Position = " + spelled(task, Role::projection, "the projection matrix") + " * " + matrices +
             " * vec4(" + attribute + ", 1.0).";
    }
  }
  return "";
}

// The uniforms that carry a term, as a person reads them.
std::string switches(const spec::Task& task, Term term) {
  std::string out;
  for (const spec::RoleInfo& info : spec::roles()) {
    if (info.term != term || info.role == Role::shininess) continue;
    if (info.per_light && task.interface.shared_light_colour()) continue;
    if (task.interface.find(info.role) == nullptr) continue;
    out += (out.empty() ? "" : " and ") + spelled(task, info.role, "");
  }
  return out;
}

const char* negative_fix(Term term) {
  switch (term) {
    case Term::diffuse:
      return "Clamp the cosine: max(dot(n, l), 0.0).";
    case Term::specular:
      return "Clamp the base of pow with max(dot(r, v), 0.0), and add specular light only where "
             "dot(n, l) > 0.";
    default:
      return "A light contribution is never negative: clamp it at zero.";
  }
}

// What sets a term's strength, for a term wrong by `factor`: the constant the assignment fixes (with
// the value the submission's render suggests), or the uniforms to use as they are.
std::string strength_hint(const spec::Task& task, Term term, float factor) {
  const std::optional<Role> coefficient = spec::coefficient_role(term);
  std::string out;
  if (coefficient && task.interface.constant(*coefficient) && !task.scenes.empty()) {
    const std::string what = std::string("the ") + spec::term_name(term) + " strength";
    if (const std::optional<float> held = held_value(task, *coefficient)) {
      char text[96];
      std::snprintf(text, sizeof text, "The assignment fixes %s at %g; yours looks like %.3g. ", what.c_str(),
                    static_cast<double>(*held), static_cast<double>(*held * factor));
      out += text;
    } else {
      out += "The assignment fixes " + what + " in the shader; yours looks " + (factor > 1 ? "larger" : "smaller") +
             ". ";
    }
  }
  if (out.empty() && task.interface.constant(Role::light_colour) && !task.lights.empty() &&
      !task.lights.front().lights.empty()) {
    const glm::vec3 c = task.lights.front().lights.front().diffuse;
    char text[128];
    std::snprintf(text, sizeof text, "The light's colour is fixed at (%g, %g, %g). ", static_cast<double>(c.x),
                  static_cast<double>(c.y), static_cast<double>(c.z));
    out += text;
  }
  const std::string own = switches(task, term);
  if (!own.empty()) out += "Use " + own + " as the grader sets " + (own.find(" and ") != std::string::npos ? "them" : "it") + ", with no factor of your own: ";
  else out += "Compare with the lecture's formula: ";
  return out;
}

// " in scene sphere/behind (a rotated sphere; light: from exactly behind ...)": the setup by
// its label and, when the task file describes it, in plain words.
std::string in_scene(const spec::Task& task, const spec::SetupName& setup) {
  const std::string described = spec::describe_setup(task, setup);
  return " in scene " + spec::setup_label(setup) + (described.empty() ? "" : " (" + described + ")");
}

}  // namespace

Finding chosen_finding(const spec::Task& task, const TermVerdict& v) {
  Finding f;
  f.severity = Severity::info;
  f.term = v.term;
  f.code = TermFaultCode{v.term, TermFault::chosen};
  f.scene = v.worst_setup;
  const std::string name = spec::term_name(v.term);
  const std::optional<Role> strength = spec::coefficient_role(v.term);
  const std::optional<float> held = strength ? held_value(task, *strength) : std::nullopt;
  const bool has_example = held.has_value();
  const double example = held.value_or(0.0f), factor = v.scale.value_or(1.0f);
  char text[320];
  if (v.exponent) {
    char own_strength[64] = "";
    if (v.scale && has_example)
      std::snprintf(own_strength, sizeof own_strength, ", and a strength of about %.2g", example * factor);
    std::snprintf(text, sizeof text,
                  "Your %s term uses an exponent of your own, about %.2g (the assignment's example is %g)%s: the "
                  "assignment lets you choose it, so the highlight's form is judged, and it is right.",
                  name.c_str(), static_cast<double>(*v.exponent),
                  static_cast<double>(held_value(task, Role::shininess).value_or(0.0f)), own_strength);
  } else if (has_example) {
    std::snprintf(text, sizeof text,
                  "Your %s term uses a strength of your own, about %.2g (the assignment's example is %g): the "
                  "assignment lets you choose it, so the term's form is judged, and it is right.",
                  name.c_str(), example * factor, example);
  } else {
    std::snprintf(text, sizeof text,
                  "Your %s term uses a strength of your own, %.3g times the example's: the assignment lets you "
                  "choose it, so the term's form is judged, and it is right.",
                  name.c_str(), factor);
  }
  f.message = text;
  return f;
}

// Longer than a screen on purpose: one paragraph of the student's wording per way a term can be
// wrong (TermFault), side by side so that they read alike.
namespace {

// The words of a term that is not finite: NaN and Inf each have their usual causes.
void word_non_finite(const TermVerdict& v, const std::string& name, const std::string& where, Finding& f) {
  bool inf_at_pixel = false, nan_at_pixel = false;
  if (v.pixel)
    for (float c : v.pixel->actual) {
      inf_at_pixel = inf_at_pixel || std::isinf(c);
      nan_at_pixel = nan_at_pixel || std::isnan(c);
    }
  const std::string kind = nan_at_pixel   ? "NaN (not a number)"
                           : inf_at_pixel ? "Inf (an overflow)"
                                          : "NaN or Inf";
  f.message = "Your " + name + " term produces NaN or Inf (values that are not finite numbers) on " +
              std::to_string(v.worst_non_finite) + (v.worst_non_finite == 1 ? " pixel" : " pixels") +
              where + "; at the pixel shown it is " + kind + ".";
  f.hint =
      "NaN usually comes from pow() of a negative base or normalize() of a zero vector: clamp the "
      "base with max(..., 0.0) before calling pow. Inf comes from an overflow, such as pow() of a "
      "base above 1, which a vector that is not normalized gives.";
}

// The message and hint of a lighting term wrong in the way `v.how` says (a strength off, when it
// is only that).
void word_the_fault(const spec::Task& task, const TermVerdict& v, const std::string& where, Finding& f) {
  const std::string name = spec::term_name(v.term);
  const std::string share = percent(v.fail_fraction) + " of the object";
  if (v.how == TermFault::nan) {
    word_non_finite(v, name, where, f);
  } else if (v.how == TermFault::negative) {
    f.message = "Your " + name + " light goes below zero on " + share + where +
                "; alone it looks black, but it darkens the other terms.";
    f.hint = negative_fix(v.term);
  } else if (v.how == TermFault::hidden_negative) {
    const std::string partner = v.partner ? spec::term_name(*v.partner) : "other";
    f.message = "Your " + name + " term looks right alone, but together with the " + partner +
                " term the picture is too dark on " + share + where +
                ": it is negative where it should be zero.";
    f.hint = negative_fix(v.term);
  } else if (v.how == TermFault::wrong_together) {
    const std::string partner = v.partner ? spec::term_name(*v.partner) : "other";
    f.message = "Your " + name + " and " + partner +
                " terms each look right alone, but together the picture differs on " + share + where +
                ": one of them may use a uniform of the other, or the two are combined other than by adding "
                "(clamped together, for example).";
    f.hint =
        "Build each term from its own uniforms only, and add the terms as they are: " + recipe(task, v.term) +
        " " + (v.partner ? recipe(task, *v.partner) : "");
  } else if (v.how == TermFault::not_switched) {
    const std::string own = switches(task, v.term);
    const std::string shown = v.partner ? spec::term_name(*v.partner) : "other";
    const bool several = own.empty() || own.find(" and ") != std::string::npos;
    f.message = "Your " + name + " term stays on when " + (own.empty() ? "its uniforms" : own) +
                (several ? " are" : " is") +
                " zero: it shows in the render of the " + shown + " term alone" + where +
                ". It takes its strength from somewhere else, such as a number in the shader.";
    f.hint = "Build it from the uniforms the grader sets: " + recipe(task, v.term);
  } else if (v.how == TermFault::missing) {
    f.message = "With only the " + name + " uniforms (" + switches(task, v.term) +
                ") switched on, your shader shows no light" + where +
                ": the term is missing, or built from other uniforms.";
    f.hint = "Build it from its own uniforms: " + recipe(task, v.term);
  } else if (v.how == TermFault::unexpected) {
    f.message = "Your " + name + " term shows light" + where + " where there should be none.";
    f.hint = "Check that the term follows the scene's light: " + recipe(task, v.term);
  } else if (v.scale) {
    char factor[32];
    std::snprintf(factor, sizeof factor, "%.2f", static_cast<double>(*v.scale));
    f.message = "Your " + name + " term has the right shape but is " + factor + " times as bright as expected" +
                where + ": its strength is off.";
    f.hint = strength_hint(task, v.term, *v.scale) + recipe(task, v.term);
  } else if (v.bias) {
    const long off = std::lround(std::abs(*v.bias) * 100);
    f.message = "Your " + name + " term is " + std::to_string(std::max(off, 1L)) + "% too " +
                (*v.bias < 0 ? "dark" : "bright") + " over the whole of its light" + where +
                ": each pixel is only a little off, but all in the same direction.";
    f.hint = "Look for a factor that is slightly off everywhere, such as an attenuation or a strength: " +
             recipe(task, v.term);
  } else {
    f.message = "Your " + name + " term differs from the expected one on " + share + where + ".";
    f.hint = "Compare with the lecture's formula: " + recipe(task, v.term);
  }
}

}  // namespace

Finding term_finding(const spec::Task& task, const TermVerdict& v) {
  Finding f;
  f.severity = Severity::error;
  f.term = v.term;
  const std::string where = in_scene(task, v.worst_setup);
  f.scene = v.worst_setup;
  if (v.pixel) {
    f.pixel = std::array<int, 2>{v.pixel->x, v.pixel->y};
    f.expected = v.pixel->expected;
    f.actual = v.pixel->actual;
    if (v.term != Term::geometry && std::isfinite(v.pixel->tolerance)) f.tolerance = v.pixel->tolerance;
  }
  if (v.term == Term::geometry) {
    f.code = TermFaultCode{Term::geometry, TermFault::misplaced};
    f.message = "The object is not where it should be on screen" + where + " (" + percent(v.fail_fraction) +
                " of its pixels are off).";
    f.hint = "Transform the position by both matrices: " + recipe(task, v.term);
    return f;
  }
  f.code = TermFaultCode{v.term, v.how};
  word_the_fault(task, v, where, f);
  return f;
}

void list_lookalikes(Finding& finding, const std::vector<const spec::Mistake*>& lookalikes) {
  if (lookalikes.empty()) return;
  std::string codes;
  for (const spec::Mistake* mistake : lookalikes) {
    if (!codes.empty()) codes += ", ";
    codes += mistake->code;
  }
  finding.hint += (finding.hint.empty() ? "" : " ");
  // Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on "..." + std::string.
  finding.hint +=
      lookalikes.size() == 1 ? "It renders like the known mistake " : "It renders like the known mistakes ";
  finding.hint += codes;
  finding.hint += lookalikes.size() == 1 ? ", but the renders cannot confirm that it is this one."
                                         : "; the renders cannot tell which, if any, it is.";
}

void explain_with_mistake(const spec::Task& task, Finding& finding, const spec::Mistake& mistake,
                          const std::string& value, double agreement) {
  finding.code = MistakeCode{mistake.code};
  finding.message = spec::with_parameter_value(mistake.message, mistake, value) +
                    (finding.scene.empty() ? "" : " It shows most" + in_scene(task, finding.scene) + ".");
  finding.hint = spec::with_parameter_value(mistake.hint, mistake, value);
  finding.agreement = agreement;
  if (mistake.parameter) {
    finding.mistake_parameter = mistake.parameter->name;
    finding.mistake_value = spec::parameter_value(*mistake.parameter, value);
  }
}

}  // namespace grader::judge
