#include "plan/plan.h"

#include <algorithm>

#include "scene/view.h"
#include "spec/contract.h"

namespace grader::plan {

std::vector<spec::Term> lighting_terms(const spec::Task& task) {
  std::vector<spec::Term> terms;
  for (spec::Term term : spec::kLightingTerms)
    if (task.judged(term)) terms.push_back(term);
  return terms;
}

Pass full_pass() {
  Pass pass{PassKind::full, {}, "full"};
  for (spec::Term term : spec::kLightingTerms) pass.terms.push_back(term);
  return pass;
}

Pass isolated_pass(spec::Term term) { return {PassKind::isolated, {term}, spec::term_name(term)}; }

Pass pair_pass(spec::Term first, spec::Term second) {
  return {PassKind::pair, {first, second},
          std::string(spec::term_name(first)) + "+" + spec::term_name(second)};
}

Pass dark_pass() { return {PassKind::dark, {}, "dark"}; }

std::vector<Pass> standard_passes(const spec::Task& task) {
  std::vector<Pass> passes = {full_pass(), dark_pass()};
  for (spec::Term term : lighting_terms(task)) passes.push_back(isolated_pass(term));
  return passes;
}

std::vector<Setup> setups(const spec::Task& task, int width, int height) {
  std::vector<Setup> out;
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  for (std::size_t s = 0; s < task.scenes.size(); ++s) {
    const spec::Scene& scene = task.scenes[s];
    for (const std::string& light_name : scene.lights) {
      const spec::Light* light = task.light(light_name);
      const auto l = static_cast<std::size_t>(light - task.lights.data());
      out.push_back({s, l, scene.name + "/" + light_name, scene::scene_uniforms(scene, *light, aspect)});
    }
  }
  return out;
}

UniformSet pass_uniforms(const Setup& setup, const Pass& pass) {
  UniformSet uniforms = setup.uniforms;
  for (spec::Term term : spec::kLightingTerms) {
    if (std::find(pass.terms.begin(), pass.terms.end(), term) != pass.terms.end()) continue;
    for (const char* name : spec::term_switches(term)) set_uniform(uniforms, name, glm::vec3(0.0f));
  }
  return uniforms;
}

}  // namespace grader::plan
