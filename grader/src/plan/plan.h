// The render plan: which scenes x light setups are drawn, and which passes of each, and the
// uniform values of each under the task's GLSL names (bind). A pass switches lighting terms on
// or off by zeroing both the material coefficient and the light intensity of every term that
// is off (on every light), so a shader that ignores one uniform cannot leak one term into
// another's render; with one light colour for every term, only the coefficient.
#pragma once

#include <string>
#include <vector>

#include <optional>

#include "core/uniforms.h"
#include "scene/view.h"
#include "spec/task.h"

namespace grader::plan {

enum class PassKind {
  full,      // every term on: what a viewer sees
  isolated,  // one lighting term on
  pair,      // two lighting terms on: attributes errors that show only in a sum
  dark,      // every term off: what remains is light that no uniform controls
  close_up,  // every term on, the object shrunk into the cube in front of the camera that the
             // clip volume is without a projection: drawn only for a diagnosis (close_up_pass)
  held,      // the terms no uniform switches off, together (held_pass): the base of the others
             // when there are several; never judged itself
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
  scene::SceneState state;    // every term on
  int width = 0, height = 0;  // the picture's size in pixels (spec::scene_resolution)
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

// The render of the terms no uniform switches off (spec::unswitched_terms), every other term off:
// that term's isolated pass when there is one, a pass of kind held ("held") when there are
// several; none when every term is switched.
std::optional<Pass> held_pass(const spec::Task& task);
// The render a pass is judged less, when the task has terms that no uniform switches off: they
// are in every isolated and pair render, so each is judged as its render less theirs
// (docs/judging.md section 13), with the parts of that render that are its own terms added back
// (held_parts). None for the full, dark and close-up passes, for a pass that holds every such
// term, for one that holds nothing else, and for a task without such a term.
std::optional<Pass> base_pass(const spec::Task& task, const Pass& pass);
// The terms of an isolated or pair pass that no uniform switches off, when its judged render is
// made of parts of the held render: that render split into its terms by moving the light (a term
// that does not change with it: ambient, emission) and the eye (the highlight). Empty when the
// pass's own render holds them as they are (it holds every such term, or there are none).
std::vector<spec::Term> held_parts(const spec::Task& task, const Pass& pass);
// Whether the judged render of a pass still holds the light that no uniform controls (what the
// dark pass shows): every render but one judged less the held render, unless the held part it
// adds back is the one that keeps it (the light-independent term, or else the diffuse one).
bool keeps_dark_light(const spec::Task& task, const Pass& pass);

// The setup's state with the lights moved where the diffuse and specular terms are dark for part
// of the object: every light turned to shine across the view, from eight sides 45 degrees apart
// (perpendicular to the direction from the object to the eye), then from the same eight sides
// 45 degrees behind the object; a point or spot light four times as far as it was (at least 4).
// At every pixel several of the sixteen leave only the terms that do not change with the light.
std::vector<scene::SceneState> light_probes(const scene::SceneState& state);
// The setup's state with the eye moved, the picture kept: from seventeen places around the
// object (eight sides 45 degrees apart, across the view and then halfway between that and the
// eye, and behind it), the view space translated and the projection undoing it (in world space,
// the camera position moved), the lights moved with the object. Every point keeps its pixel,
// normal and light; only the view vector changes, so the terms that do not depend on the view
// stay as they were while at every pixel one of them has no highlight, and several see the
// surface from in front.
std::vector<scene::SceneState> view_probes(const scene::SceneState& state);
// Where view_probes puts the eye, in the lighting space of `state`.
std::vector<glm::vec3> view_probe_eyes(const scene::SceneState& state);
// `state` with every lighting term not in `terms` switched off, whatever the task's switches
// (for the CPU oracle, which can switch any term).
scene::SceneState with_terms(const spec::Task& task, const scene::SceneState& state,
                             const std::vector<spec::Term>& terms);

// The passes every setup renders up front: full, dark, and one isolated pass per judged
// lighting term. Pairs are rendered only when the judge asks for them.
std::vector<Pass> standard_passes(const spec::Task& task);

// Every scene x light pairing of the task, drawn `width` x `height` pixels when graded at that
// size, a scene with its own resolution at that scaled alike (spec::scene_resolution).
std::vector<Setup> setups(const spec::Task& task, int width, int height);

// The lighting terms a task judges, in a fixed order.
std::vector<spec::Term> lighting_terms(const spec::Task& task);

// One lighting term scaled by `factor` through its material coefficient: every term is linear
// in its coefficient, so the reference drawn with these values renders what the reference with
// that term written `factor * term` would (verify's term-scaling mutants).
struct TermScale {
  spec::Term term = spec::Term::diffuse;
  float factor = 1.0f;
};
// Whether the task declares a coefficient for the term, to scale it by.
bool scalable(const spec::Task& task, spec::Term term);

// The setup's values with every lighting term not in the pass switched off (and `scale` applied).
scene::SceneState pass_state(const spec::Task& task, const Setup& setup, const Pass& pass,
                             const std::optional<TermScale>& scale = std::nullopt);
// The values under the GLSL names the interface declares: every declared uniform, a light
// slot the setup does not fill set dark (no intensity).
UniformSet bind(const spec::Interface& interface, const scene::SceneState& state);
// bind(pass_state(...)).
UniformSet pass_uniforms(const spec::Task& task, const Setup& setup, const Pass& pass,
                         const std::optional<TermScale>& scale = std::nullopt);

// Small changes of the inputs that a correct shader may compute a little differently: the
// lights (a direction, or a position seen from the object), the normals and the view (the
// object turned about its centre) turned by `degrees` about two axes, the exponent changed by
// `degrees` percent, and spot cones widened.
// Rendering the reference under each shows where the lighting is numerically sensitive.
std::vector<scene::SceneState> perturbations(const spec::Task& task, const scene::SceneState& state,
                                             float degrees);

}  // namespace grader::plan
