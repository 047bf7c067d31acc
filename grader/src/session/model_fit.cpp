#include "session/model_fit.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "judge/compare.h"
#include "oracle/oracle.h"
#include "scene/mesh.h"

namespace grader::runner {

namespace {

// The task with the candidate's model and judged lighting terms (geometry as it was).
spec::Task with_candidate(const spec::Task& task, const ModelCandidate& c) {
  spec::Task out = task;
  out.model = c.model;
  std::vector<spec::JudgedTerm> terms;
  for (const spec::JudgedTerm& t : task.terms)
    if (t.term == spec::Term::geometry) terms.push_back(t);
  for (spec::Term term : c.terms) {
    const spec::JudgedTerm* was = task.judged(term);
    terms.push_back(was ? *was : spec::JudgedTerm{term, 1.0, task.tolerance});
  }
  out.terms = std::move(terms);
  return out;
}

}  // namespace

Result<std::vector<ModelFit>> fit_models(const spec::Task& task, Session& session,
                                         const std::vector<ModelCandidate>& candidates) {
  std::vector<ModelFit> fits;
  for (const ModelCandidate& c : candidates) {
    ModelFit fit;
    fit.candidate = c;
    fits.push_back(std::move(fit));
  }
  std::vector<spec::Task> tasks;
  for (const ModelCandidate& c : candidates) tasks.push_back(with_candidate(task, c));
  std::map<std::size_t, scene::Mesh> meshes;
  const plan::Pass full = plan::full_pass();
  for (std::size_t s = 0; s < session.setups().size(); ++s) {
    const plan::Setup& setup = session.setups()[s];
    auto mesh = meshes.find(setup.scene);
    if (mesh == meshes.end()) {
      Result<scene::Mesh> built = scene::build_mesh(task.scenes[setup.scene].mesh);
      if (!built) return std::unexpected(built.error());
      mesh = meshes.emplace(setup.scene, std::move(*built)).first;
    }
    const Image& reference = session.reference_render(s, full);
    const std::vector<float>& sensitivity = session.sensitivity(s, full);
    const scene::SceneState state = plan::pass_state(task, setup, full);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const Image expected = oracle::render(tasks[i], mesh->second, state, setup.width, setup.height);
      const std::vector<float> tolerance = judge::tolerance_image(expected, task.tolerance, sensitivity);
      const judge::Comparison c = judge::compare(
          {&expected, &reference, &tolerance, task.tolerance.edge_radius, judge::ValueMode::display});
      ModelFit& fit = fits[i];
      ++fit.setups;
      const double fraction = c.fail_fraction();
      if (c.non_finite > 0 || fraction > task.tolerance.max_fail_fraction) ++fit.disagreeing;
      if (fraction > fit.worst || (c.non_finite > 0 && fit.worst < 1.0)) {
        fit.worst = c.non_finite > 0 ? std::max(fraction, 1.0) : fraction;
        fit.worst_setup = setup.name;
      }
    }
  }
  return fits;
}

std::string describe_model(const spec::Model& m, const std::vector<spec::Term>& terms) {
  if (m.headlight) return "the headlight model (kd / 4 to kd by |n.v|)";
  std::string out;
  for (std::size_t i = 0; i < terms.size(); ++i) out += (i ? " + " : "") + std::string(spec::term_name(terms[i]));
  const bool specular = std::find(terms.begin(), terms.end(), spec::Term::specular) != terms.end();
  if (specular)
    out += std::string(", ") + (m.highlight == spec::Highlight::blinn ? "Blinn-Phong" : "Phong") + " highlight" +
           (m.highlight_gated ? " gated by n.l > 0" : " not gated");
  const char* shading[] = {"per fragment", "per vertex", "with face normals"};
  out += std::string(", ") + shading[static_cast<int>(m.shading)];
  if (m.attenuation) out += ", attenuated";
  if (m.ambient_attenuated) out += " (the ambient too)";
  if (!m.ambient_per_light) out += ", the material's ambient alone";
  return out;
}

std::vector<ModelVariation> model_variations(const spec::Task& task) {
  std::vector<ModelVariation> out;
  const spec::Model& m = task.model;
  if (m.headlight) return out;
  auto vary = [&](auto change, std::string key_and_value) {
    spec::Model v = m;
    change(v);
    out.push_back({v, std::move(key_and_value)});
  };
  if (task.judged(spec::Term::specular)) {
    vary([](spec::Model& v) { v.highlight_gated = !v.highlight_gated; },
         std::string("highlight_gated = ") + (m.highlight_gated ? "false" : "true"));
    vary([](spec::Model& v) {
      v.highlight = v.highlight == spec::Highlight::phong ? spec::Highlight::blinn : spec::Highlight::phong;
    }, std::string("highlight = \"") + (m.highlight == spec::Highlight::phong ? "blinn" : "phong") + "\"");
  }
  const char* shading[] = {"fragment", "vertex", "face"};
  for (spec::Shading s : {spec::Shading::fragment, spec::Shading::vertex, spec::Shading::face})
    if (s != m.shading)
      vary([s](spec::Model& v) { v.shading = s; }, std::string("shading = \"") + shading[static_cast<int>(s)] + "\"");
  const bool placed_lights = std::any_of(task.lights.begin(), task.lights.end(), [](const spec::LightSetup& l) {
    return std::any_of(l.lights.begin(), l.lights.end(), [](const spec::Light& light) {
      return light.kind == spec::LightKind::point || light.kind == spec::LightKind::spot;
    });
  });
  if (placed_lights)
    vary([](spec::Model& v) { v.attenuation = !v.attenuation; v.ambient_attenuated = false; },
         std::string("attenuation = ") + (m.attenuation ? "false" : "true"));
  if (task.judged(spec::Term::ambient) && placed_lights && m.ambient_per_light)
    vary([](spec::Model& v) { v.ambient_attenuated = !v.ambient_attenuated; },
         std::string("ambient_attenuated = ") + (m.ambient_attenuated ? "false" : "true"));
  return out;
}

namespace {

// What `grader check` and `grade` say of a reference that disagrees with its own [model].
std::string warning_of(const spec::Task& task, const ModelFit& fit) {
  if (fit.disagreeing == 0) return std::string();
  char share[32];
  std::snprintf(share, sizeof share, "%.1f%%", fit.worst * 100);
  return "the task's reference disagrees with the CPU evaluation of its own [model] in " +
         std::to_string(fit.disagreeing) + " of " + std::to_string(fit.setups) + " setups (worst " +
         spec::setup_label(fit.worst_setup) + ", " + share + " of its pixels), so it may grade right work " +
         "as wrong: run `grader verify " + task.folder + "` before grading with it";
}

}  // namespace

Result<std::string> declared_model_warning(const spec::Task& task, Session& session) {
  // A function of the task's files and folder, the renderer and the setups as drawn (a caller
  // may change the scenes or the size in memory), kept in the render cache beside the renders it is made
  // of: a check in a fresh process would otherwise spend some 13 ms on it every time.
  const std::vector<spec::Term> terms = plan::lighting_terms(task);
  CacheKey key;
  key.add(std::string("declared model warning 1 ") + GRADER_VERSION).add(session.task_digest()).add(session.renderer());
  key.add(task.folder);  // the warning names it
  key.add(describe_model(task.model, terms));
  key.add(&task.tolerance.absolute, sizeof task.tolerance.absolute)
      .add(&task.tolerance.sensitivity, sizeof task.tolerance.sensitivity)
      .add(&task.tolerance.max_fail_fraction, sizeof task.tolerance.max_fail_fraction)
      .add(static_cast<std::int64_t>(task.tolerance.edge_radius));
  for (const plan::Setup& s : session.setups())
    key.add(spec::setup_label(s.name)).add(static_cast<std::int64_t>(s.width)).add(static_cast<std::int64_t>(s.height));
  if (std::optional<std::string> kept = session.cache().load_text(key)) return *kept;
  Result<std::vector<ModelFit>> fits = fit_models(task, session, {{task.model, terms}});
  if (!fits) return std::unexpected(fits.error());
  std::string warning = warning_of(task, fits->front());
  session.cache().store_text(key, warning);
  return warning;
}

}  // namespace grader::runner
