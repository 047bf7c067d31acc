// What a student reads about a wrong term: what is wrong, where, and what to try.
#include <cmath>
#include <cstdio>

#include "judge/judge.h"
#include "spec/contract.h"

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

// How each term is built, as the lecture writes it.
const char* recipe(Term term) {
  switch (term) {
    case Term::ambient:
      return "ambient = uKa * uLightAmbient.";
    case Term::diffuse:
      return "diffuse = uKd * uLightDiffuse * max(dot(n, l), 0.0), with n the normalized "
             "view-space normal and l the unit vector towards the light.";
    case Term::specular:
      return "specular = uKs * uLightSpecular * pow(max(dot(r, v), 0.0), uShininess) where "
             "dot(n, l) > 0, with r = reflect(-l, n) and v = normalize(-p).";
    case Term::emission:
      return "emission = uKe, added as it is.";
    case Term::geometry:
      return "gl_Position = uProjectionMatrix * uModelViewMatrix * vec4(aPosition, 1.0).";
  }
  return "";
}

// The uniforms that carry a term, as a person reads them.
std::string switches(Term term) {
  std::string out;
  for (const char* name : spec::term_switches(term)) out += (out.empty() ? "" : " and ") + std::string(name);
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

}  // namespace

// Longer than a screen on purpose: one paragraph of the student's wording per way a term can be
// wrong (TermFault), side by side so that they read alike.
Finding term_finding(const TermVerdict& v) {
  Finding f;
  f.severity = Severity::error;
  f.term = v.term;
  const std::string name = spec::term_name(v.term);
  const std::string where = " in scene " + spec::setup_label(v.worst_setup);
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
    f.hint = std::string("Transform the position by both matrices: ") + recipe(v.term);
    return f;
  }
  f.code = TermFaultCode{v.term, v.how};
  const std::string share = percent(v.fail_fraction) + " of the object";
  if (v.how == TermFault::nan) {
    // NaN (an undefined result) and Inf (an overflow) each have their usual causes.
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
    f.hint = "Build each term from its own uniforms only, and add the terms as they are: " +
             std::string(recipe(v.term)) + " " + (v.partner ? recipe(*v.partner) : "");
  } else if (v.how == TermFault::missing) {
    f.message = "With only the " + name + " uniforms (" + switches(v.term) +
                ") switched on, your shader shows no light" + where +
                ": the term is missing, or built from other uniforms.";
    f.hint = std::string("Build it from its own uniforms: ") + recipe(v.term);
  } else if (v.how == TermFault::unexpected) {
    f.message = "Your " + name + " term shows light" + where + " where there should be none.";
    f.hint = std::string("Check that the term follows the scene's light: ") + recipe(v.term);
  } else {
    f.message = "Your " + name + " term differs from the expected one on " + share + where + ".";
    f.hint = std::string("Compare with the lecture's formula: ") + recipe(v.term);
  }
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

void explain_with_mistake(Finding& finding, const spec::Mistake& mistake, double agreement) {
  finding.code = MistakeCode{mistake.code};
  finding.message =
      mistake.message +
      (finding.scene.empty() ? "" : " It shows most in scene " + spec::setup_label(finding.scene) + ".");
  finding.hint = mistake.hint;
  finding.agreement = agreement;
}

}  // namespace grader::judge
