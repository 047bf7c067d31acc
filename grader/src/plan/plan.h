// The render plan: which scenes x light setups are drawn, and which passes of each. A pass
// switches lighting terms on or off by zeroing both the material coefficient and the light
// intensity of every term that is off, so a shader that ignores one uniform cannot leak one
// term into another's render.
#pragma once

#include <string>
#include <vector>

#include "core/uniforms.h"
#include "spec/task.h"

namespace grader::plan {

enum class PassKind {
  full,      // every term on: what a viewer sees
  isolated,  // one lighting term on
  pair,      // two lighting terms on: attributes errors that show only in a sum
  dark,      // every term off: what remains is light that no uniform controls
  close_up,  // every term on, the object shrunk into the cube in front of the camera that the
             // clip volume is without a projection: drawn only for a diagnosis (close_up_pass)
};

struct Pass {
  PassKind kind = PassKind::full;
  std::vector<spec::Term> terms;  // the lighting terms switched on
  std::string name;               // "full", "ambient", "ambient+diffuse", "dark"
};

// One scene lit by one light setup.
struct Setup {
  std::size_t scene = 0;
  std::size_t light = 0;
  spec::SetupName name;
  spec::LightKind light_kind = spec::LightKind::directional;
  UniformSet uniforms;
};

Pass full_pass();
Pass isolated_pass(spec::Term term);
Pass pair_pass(spec::Term first, spec::Term second);
Pass dark_pass();
// The full picture of the object turned as the scene has it, but shrunk to 0.15 and moved 0.6 in
// front of the camera, inside the unit cube of clip space: a shader that skips the projection
// puts it on screen there as much as one that applies it, while a position that is nowhere in
// any case (w = 0, NaN) stays nowhere. It tells apart the geometry mistakes that draw nothing
// in every scene; never part of a verdict.
Pass close_up_pass();

// The passes every setup renders up front: full, dark, and one isolated pass per judged
// lighting term. Pairs are rendered only when the judge asks for them.
std::vector<Pass> standard_passes(const spec::Task& task);

std::vector<Setup> setups(const spec::Task& task, int width, int height);

// The lighting terms a task judges, in a fixed order.
std::vector<spec::Term> lighting_terms(const spec::Task& task);

// The setup's uniforms with every lighting term not in the pass switched off.
UniformSet pass_uniforms(const Setup& setup, const Pass& pass);

// One lighting term scaled by `factor` through its material coefficient: every term is linear
// in its coefficient, so the reference drawn with these uniforms renders what the reference
// with that term written `factor * term` would (verify's term-scaling mutants).
struct TermScale {
  spec::Term term = spec::Term::diffuse;
  float factor = 1.0f;
};
void scale_term(UniformSet& uniforms, const TermScale& scale);
// Whether a term has a material coefficient to scale.
bool scalable(spec::Term term);

// Small changes of the inputs that a correct shader may compute a little differently: the
// light (its direction, or its position seen from the object), the normals and the view (the
// object turned about its centre) turned by `degrees` about two axes, the exponent changed by
// `degrees` percent, and a spot cone widened.
// Rendering the reference under each shows where the lighting is numerically sensitive.
std::vector<UniformSet> perturbations(const Setup& setup, const UniformSet& uniforms, float degrees);

}  // namespace grader::plan
