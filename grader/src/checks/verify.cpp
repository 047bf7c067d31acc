#include "checks/verify.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "frontend/frontend.h"
#include "frontend/interface.h"
#include "judge/compare.h"
#include "oracle/oracle.h"
#include "report/names.h"
#include "scene/mesh.h"
#include "session/model_fit.h"
#include "session/session.h"
#include "session/submission_files.h"

namespace grader::runner {

namespace {

// On some of the task's scenes only, a submission labelled with the wrong terms `own` may pass
// (the scenes do not show its mistake) or fail on some of them; never on a term not among them.
// The mistake its findings name is not held to its label: telling apart mistakes that look
// alike needs the scenes left out.
bool within_own_terms(Verdict verdict, const std::set<spec::Term>& wrong, const std::set<spec::Term>& own) {
  if (verdict == Verdict::pass) return wrong.empty();
  return verdict == Verdict::fail && !wrong.empty() &&
         std::includes(own.begin(), own.end(), wrong.begin(), wrong.end());
}

bool matches_in_scope(const Sample& sample, const SampleOutcome& outcome) {
  if (outcome.matches || sample.verdict != Verdict::fail) return outcome.matches;
  return within_own_terms(outcome.got_verdict, outcome.got_wrong, sample.wrong);
}

}  // namespace

bool MistakeRow::ok() const {
  if (!scoped) return detected && named;
  const std::set<spec::Term> own(mistake.terms.begin(), mistake.terms.end());
  return within_own_terms(got_verdict, got_wrong, own);
}

std::vector<std::string> variation_values(const spec::MistakeParameter& parameter) {
  if (!parameter.numeric || parameter.high <= parameter.low) return {};
  const bool logarithmic = spec::searched_by_logarithm(parameter);
  std::vector<std::string> out;
  for (double share : {0.25, 0.5, 0.75}) {
    const double value = logarithmic ? parameter.low * std::pow(parameter.high / parameter.low, share)
                                     : parameter.low + share * (parameter.high - parameter.low);
    out.push_back(spec::glsl_float(value));
  }
  return out;
}

bool TaskVerification::ok() const {
  return std::all_of(rows.begin(), rows.end(), [](const VerifyRow& row) { return row.outcome.matches; }) &&
         std::all_of(mistakes.begin(), mistakes.end(), [](const MistakeRow& row) { return row.ok(); }) &&
         std::all_of(oracle.begin(), oracle.end(), [](const OracleRow& row) { return row.ok; }) &&
         std::all_of(scaling.begin(), scaling.end(), [](const ScalingRow& row) { return row.ok(); });
}

namespace {

// The reference's reflection; none when it cannot be read or does not link (the session says why).
std::optional<frontend::Analysis> reference_analysis(const spec::Task& task) {
  auto sources = read_reference(task);
  if (!sources) return std::nullopt;
  frontend::Analysis analysis =
      frontend::analyze({task.vertex_file, (*sources)[0]}, {task.fragment_file, (*sources)[1]}, task.glsl);
  if (!analysis.linked) return std::nullopt;
  return analysis;
}

// Why a reference may disagree with the oracle, from its shaders and the failing setups.
std::vector<std::string> oracle_hints(const spec::Task& task, const std::vector<OracleRow>& rows) {
  std::vector<std::string> hints;
  const std::optional<frontend::Analysis> reflected = reference_analysis(task);
  if (!reflected) return hints;
  const frontend::Analysis& analysis = *reflected;
  for (const frontend::UnsetUniform& u : frontend::check_interface(analysis, task).unset)
    hints.push_back("the reference reads '" + u.name + "', which the task neither declares nor fixes, so it " +
                    (u.zero ? "stays zero" : "keeps its initializer") +
                    ": declare its role in [interface.uniforms], or set it in [interface.fixed]");
  // Normals turned by the model-view matrix tilt off the surface under a non-uniform scale.
  const spec::UniformBinding* normal = task.interface.find(spec::Role::normal_matrix);
  const bool reads_normal_matrix = normal != nullptr && frontend::find_uniform(analysis.uniforms, normal->name);
  if (!reads_normal_matrix && task.model.shading != spec::Shading::face) {
    std::set<std::string> uneven;
    for (const OracleRow& row : rows) {
      if (row.ok) continue;
      for (const spec::Scene& scene : task.scenes) {
        const glm::vec3 s = glm::abs(scene.model.scale);
        if (scene.name == row.setup.scene && (s.x != s.y || s.y != s.z)) uneven.insert(scene.name);
      }
    }
    for (const std::string& scene : uneven)
      hints.push_back("the reference reads no normal matrix" +
                      (normal ? " ('" + normal->name + "')" : std::string()) + ", and scene '" + scene +
                      "' scales unevenly: normals turned by the model-view matrix tilt off the surface there. "
                      "Turn them by the inverse transpose, or give the scene a uniform scale");
  }
  return hints;
}

// The declared uniforms the reference never reads and the model does not need (a normal matrix
// the reference computes otherwise, a light direction of a task with point lights only): a
// student who reads one is graded with it, so it is a warning, not an error.
std::vector<std::string> unused_declarations(const spec::Task& task) {
  std::vector<std::string> out;
  const std::optional<frontend::Analysis> reflected = reference_analysis(task);
  if (!reflected) return out;
  const frontend::Analysis& analysis = *reflected;
  const std::vector<spec::NeededRole> needed = spec::needed_roles(task);
  for (const spec::UniformBinding& b : task.interface.uniforms) {
    if (frontend::find_uniform(analysis.uniforms, b.name) != nullptr) continue;
    const bool is_needed = std::any_of(needed.begin(), needed.end(), [&](const spec::NeededRole& n) {
      return n.role == b.role && n.light == b.light;
    });
    if (is_needed) continue;
    out.push_back("'" + b.name + "' (" + spec::role_info(b.role).name +
                  ") is declared, but the reference never reads it and the model does not need it: the grader "
                  "sets it for students who read it; leave it out of [interface.uniforms] if the course's "
                  "framework does not set it either");
  }
  return out;
}

}  // namespace

namespace {

// One task's verification, phase by phase, each phase adding its rows to `result` and telling
// the callbacks as they come.
class Verifier {
 public:
  Verifier(const spec::Task& task, Session& session, const VerifyCallbacks& callbacks, bool scoped)
      : task_(task), session_(session), callbacks_(callbacks), scoped_(scoped) {
    result_.task = task.name;
    result_.renderer = session.renderer();
  }
  ~Verifier() {
    std::error_code ec;
    if (!scratch_.empty()) std::filesystem::remove_all(scratch_, ec);
  }

  // The reference and every sample of the task, each against its label.
  void samples(const std::vector<Sample>& samples) {
    std::vector<Sample> work;
    work.push_back(
        {task_.name, "(reference)", task_.reference_dir, "the reference solution", Verdict::pass, {}, {}});
    for (const Sample& sample : samples)
      if (sample.task == task_.name) work.push_back(sample);
    for (const Sample& sample : work) {
      const Report report = session_.check(Submission{sample.folder, "", ""});
      count_diagnosis(report, sample.codes);
      VerifyRow row{sample, compare_with_expectation(sample, report), report.seconds, 0, 0};
      if (scoped_) row.outcome.matches = matches_in_scope(sample, row.outcome);
      for (const TermReport& term : report.terms) {
        row.worst_excess = std::max(row.worst_excess, term.worst_excess);
        row.worst_fail_fraction = std::max(row.worst_fail_fraction, term.fail_fraction);
      }
      if (result_.setups.empty())
        for (const SceneReport& scene : report.scenes) result_.setups.push_back(scene.name);
      if (callbacks_.on_row) callbacks_.on_row(row);
      result_.rows.push_back(std::move(row));
    }
  }

  // Mutation testing: each library mistake, graded as a submission; a family at each of its
  // listed values.
  Result<void> mistakes() {
    for (const spec::Mistake& mistake : task_.mistakes) {
      if (!mistake.parameter) {
        grade_mistake(mistake, mistake.folder, "");
        continue;
      }
      for (const std::string& value : mistake.parameter->values) {
        Result<std::string> folder = variant_folder(mistake, value);
        if (!folder) return std::unexpected(folder.error());
        grade_mistake(mistake, *folder, value);
      }
    }
    return {};
  }

  // Students' variations of each family with a numeric parameter: is the mistake still named?
  Result<void> variations() {
    for (const spec::Mistake& mistake : task_.mistakes) {
      if (!mistake.parameter || !mistake.parameter->numeric) continue;
      for (const std::string& value : variation_values(*mistake.parameter)) {
        Result<std::string> folder = variant_folder(mistake, value);
        if (!folder) return std::unexpected(folder.error());
        const Report report = session_.check(Submission{*folder, "", ""});
        count_diagnosis(report, std::set<std::string>{mistake.code});
        VariationRow row{mistake, value, report.verdict, wrong_terms(report), false, {}};
        for (const Finding& f : report.findings)
          if (report::code_name(f.code) == mistake.code && explaining_mistake(f)) {
            row.named = true;
            row.named_value = f.mistake_value;
          }
        result_.variations.push_back(std::move(row));
      }
    }
    return {};
  }

  // Term-scaling mutants: how small an error in each term the scenes catch. On some scenes only
  // a scaled term may pass, but is never blamed on another term.
  void scaling() {
    for (spec::Term term : plan::lighting_terms(task_)) {
      if (!plan::scalable(task_, term)) continue;
      for (float factor : kScalingFactors) {
        const Report report = session_.check_scaled(Submission{task_.reference_dir, "", ""}, {term, factor});
        ScalingRow row{term, factor, false, {}};
        for (const TermReport& t : report.terms) {
          if (t.status != TermStatus::wrong) continue;
          if (t.term == term)
            row.caught = true;
          else
            row.others_wrong.insert(t.term);
        }
        if (callbacks_.on_scaling) callbacks_.on_scaling(row);
        result_.scaling.push_back(std::move(row));
      }
    }
  }

  // A scene is redundant when every mistake it detects (in any of its light setups) is detected
  // by another scene too. Scenes that can each be dropped alone may not all go together, so
  // the largest set that can go at once is found as well (greedily, scene order).
  void redundant_scenes() {
    if (result_.mistakes.empty()) return;
    std::vector<std::string> scene_names;
    for (const spec::SetupName& setup : result_.setups)
      if (std::find(scene_names.begin(), scene_names.end(), setup.scene) == scene_names.end())
        scene_names.push_back(setup.scene);
    // Which scenes detect each mistake.
    std::vector<std::set<std::string>> detecting;
    for (const MistakeRow& row : result_.mistakes) {
      std::set<std::string> by;
      for (const spec::SetupName& setup : row.detected_by) by.insert(setup.scene);
      detecting.push_back(std::move(by));
    }
    auto still_detected = [&](const std::set<std::string>& dropped) {
      return std::all_of(detecting.begin(), detecting.end(), [&](const std::set<std::string>& by) {
        return by.empty() ||
               std::any_of(by.begin(), by.end(), [&](const std::string& s) { return !dropped.contains(s); });
      });
    };
    std::set<std::string> together;
    for (const std::string& scene : scene_names) {
      if (still_detected({scene})) result_.redundant.push_back(scene);
      std::set<std::string> more = together;
      more.insert(scene);
      if (still_detected(more)) together = std::move(more);
    }
    for (const std::string& scene : scene_names)
      if (together.contains(scene)) result_.droppable_together.push_back(scene);
  }

  // The reference means what the task declares: an independent CPU evaluation of its [model]
  // agrees with it, in every setup and standard pass. A mesh that cannot be built is a problem.
  Result<void> oracle() {
    std::map<std::size_t, scene::Mesh> meshes;
    for (std::size_t s = 0; s < session_.setups().size(); ++s) {
      const plan::Setup& setup = session_.setups()[s];
      auto mesh = meshes.find(setup.scene);
      if (mesh == meshes.end()) {
        Result<scene::Mesh> built = scene::build_mesh(task_.scenes[setup.scene].mesh);
        if (!built) return std::unexpected(built.error());
        mesh = meshes.emplace(setup.scene, std::move(*built)).first;
      }
      for (const plan::Pass& pass : plan::standard_passes(task_)) {
        const OracleRow row = oracle_row(s, pass, mesh->second);
        if (callbacks_.on_oracle) callbacks_.on_oracle(row);
        result_.oracle.push_back(row);
      }
    }
    if (std::any_of(result_.oracle.begin(), result_.oracle.end(), [](const OracleRow& r) { return !r.ok; })) {
      result_.oracle_hints = oracle_hints(task_, result_.oracle);
      if (Result<void> fitted = model_hints(); !fitted) return fitted;
    }
    return {};
  }

  TaskVerification& result() { return result_; }

  // Where the declared model disagrees: each [model] key whose other value makes the CPU oracle
  // agree with the reference in every setup, as a hint naming the key.
  Result<void> model_hints() {
    std::vector<ModelCandidate> candidates;
    const std::vector<ModelVariation> variations = model_variations(task_);
    for (const ModelVariation& v : variations) candidates.push_back({v.model, plan::lighting_terms(task_)});
    Result<std::vector<ModelFit>> fits = fit_models(task_, session_, candidates);
    if (!fits) return std::unexpected(fits.error());
    for (std::size_t i = 0; i < fits->size(); ++i)
      if ((*fits)[i].agrees())
        result_.oracle_hints.push_back("the reference agrees with the CPU oracle in every setup with [model] " +
                                       variations[i].key_and_value + ": check that key in " + task_.spec_path);
    return {};
  }

 private:
  // A mistake's files with its parameter at `value`, in a folder of the scratch folder.
  Result<std::string> variant_folder(const spec::Mistake& mistake, const std::string& value) {
    if (scratch_.empty()) {
      std::string pattern = (std::filesystem::temp_directory_path() / "grader-variants-XXXXXX").string();
      if (::mkdtemp(pattern.data()) == nullptr) return fail("cannot make a folder for mistake variants under /tmp");
      scratch_ = pattern;
    }
    const std::string folder = (std::filesystem::path(scratch_) / std::to_string(variants_++)).string();
    if (Result<void> written = write_mistake_files(task_, mistake, value, folder); !written)
      return std::unexpected(written.error());
    return folder;
  }

  // Grades one library mistake (at `value` of its parameter, in `folder`) as a submission.
  void grade_mistake(const spec::Mistake& mistake, const std::string& folder, const std::string& value) {
    const Report report = session_.check(Submission{folder, "", ""});
    count_diagnosis(report, std::set<std::string>{mistake.code});
    MistakeRow row;
    row.mistake = mistake;
    row.value = value;
    row.scoped = scoped_;
    row.got_verdict = report.verdict;
    row.got_wrong = wrong_terms(report);
    const std::set<spec::Term> expected(mistake.terms.begin(), mistake.terms.end());
    row.detected = report.verdict == Verdict::fail && row.got_wrong == expected;
    // Named as the report names it: a term's own finding may carry the same code.
    row.named = std::any_of(report.findings.begin(), report.findings.end(),
                            [&](const Finding& f) { return report::code_name(f.code) == mistake.code; });
    for (const SceneReport& scene : report.scenes) {
      const bool shows = std::any_of(scene.wrong.begin(), scene.wrong.end(),
                                     [&](spec::Term term) { return expected.contains(term); });
      if (shows) row.detected_by.push_back(scene.name);
    }
    row.seconds = report.seconds;
    row.weakest_fail_fraction = 1.0;
    for (const TermReport& term : report.terms)
      if (expected.contains(term.term))
        row.weakest_fail_fraction = std::min(row.weakest_fail_fraction, term.fail_fraction);
    if (callbacks_.on_mistake) callbacks_.on_mistake(row);
    result_.mistakes.push_back(std::move(row));
  }

  // Counts a failing report's library mistakes, each once, against the codes its label gives.
  void count_diagnosis(const Report& report, const std::optional<std::set<std::string>>& labelled) {
    if (report.verdict != Verdict::fail) return;
    DiagnosisFigures& d = result_.diagnosis;
    ++d.failing;
    std::set<std::string> names;
    for (const Finding& f : report.findings)
      if (const MistakeCode* m = explaining_mistake(f)) names.insert(m->code);
    if (!names.empty()) ++d.named;
    for (const std::string& name : names) {
      ++d.names;
      if (!labelled)
        ++d.unlabelled;
      else if (labelled->contains(name))
        ++d.right;
    }
  }

  // The reference's render of one pass of setup `s` against the oracle's, with the tolerance the
  // grader judges submissions with (sensitivity included), and advice when they cover different
  // pixels.
  OracleRow oracle_row(std::size_t s, const plan::Pass& pass, const scene::Mesh& mesh) {
    const plan::Setup& setup = session_.setups()[s];
    const Image& reference = session_.reference_render(s, pass);
    // The oracle can switch any term: a pass judged from the held render (plan::base_pass,
    // held_parts) is, for it, its own terms alone, so the reference's split is checked too.
    scene::SceneState state = plan::pass_state(task_, setup, pass);
    if (plan::base_pass(task_, pass) || !plan::held_parts(task_, pass).empty())
      state = plan::with_terms(task_, state, pass.terms);
    std::optional<Image> expected = oracle::render(task_, mesh, state, setup.width, setup.height);
    const spec::JudgedTerm* judged =
        pass.kind == plan::PassKind::isolated ? task_.judged(pass.terms.front()) : nullptr;
    const std::vector<float> tolerance = judge::tolerance_image(
        *expected, judged ? judged->tolerance : task_.tolerance, session_.sensitivity(s, pass));
    const judge::ValueMode mode =
        pass.kind == plan::PassKind::isolated ? judge::ValueMode::contribution : judge::ValueMode::display;
    const judge::Comparison c =
        judge::compare({&*expected, &reference, &tolerance, task_.tolerance.edge_radius, mode});
    const judge::CoverageComparison coverage = judge::compare_coverage(*expected, reference, 1);
    OracleRow row{setup.name,   pass.name, c.fail_fraction(), c.worst_excess, c.non_finite,
                  coverage.mismatch_fraction(), false, ""};
    row.ok = c.non_finite == 0 && row.fail_fraction <= task_.tolerance.max_fail_fraction &&
             row.coverage_mismatch <= task_.tolerance.max_fail_fraction;
    if (row.coverage_mismatch > task_.tolerance.max_fail_fraction) {
      const spec::Scene& scene = task_.scenes[setup.scene];
      const std::string shape =
          scene.mesh.shape == "obj" ? "the OBJ mesh " + scene.mesh.file : "its " + scene.mesh.shape;
      char text[512];
      std::snprintf(text, sizeof text,
                    "the reference and the CPU oracle cover different pixels: %.0f%% of the %zu either "
                    "covers, in scene '%s' (%s, drawn at %d px). An object that small or thin on screen is "
                    "rasterized differently by each renderer: make it larger (the camera closer, a larger "
                    "scale) or the scene's resolution higher; an object cut by the near plane or partly "
                    "behind the camera shows the same",
                    row.coverage_mismatch * 100, coverage.union_covered, scene.name.c_str(), shape.c_str(),
                    setup.width);
      row.coverage_advice = text;
    }
    return row;
  }

  const spec::Task& task_;
  Session& session_;
  const VerifyCallbacks& callbacks_;
  const bool scoped_;
  TaskVerification result_;
  std::string scratch_;  // where the mistakes' variants are written; removed at the end
  std::size_t variants_ = 0;
};

}  // namespace

namespace {

// Where the reference lights in the other space: a hint naming [interface] space when the
// declared model agrees there in every setup; empty otherwise (or when that task cannot open).
std::string space_hint(const spec::Task& task, const CheckOptions& options) {
  spec::Task flipped = task;
  flipped.interface.space = task.interface.space == spec::Space::view ? spec::Space::world : spec::Space::view;
  auto session = Session::open(flipped, options);
  if (!session) return "";
  Result<std::vector<ModelFit>> fits = fit_models(flipped, **session, {{task.model, plan::lighting_terms(task)}});
  if (!fits || !fits->front().agrees()) return "";
  return std::string("the reference agrees with the CPU oracle in every setup when it lights in ") +
         (flipped.interface.space == spec::Space::view ? "view" : "world") + " space: check [interface] space in " +
         task.spec_path;
}

}  // namespace

Result<TaskVerification> verify_task(const spec::Task& whole_task, const std::vector<Sample>& samples,
                                     const CheckOptions& options, const VerifyCallbacks& callbacks,
                                     const std::vector<std::string>& only) {
  const bool scoped = !only.empty();
  const Result<spec::Task> scoped_task = scoped ? spec::only_scenes(whole_task, only) : whole_task;
  if (!scoped_task) return std::unexpected(scoped_task.error());
  const spec::Task& task = *scoped_task;
  auto session = Session::open(task, options);
  if (!session) return std::unexpected(session.error());
  Verifier verifier(task, **session, callbacks, scoped);
  verifier.samples(samples);
  if (auto graded = verifier.mistakes(); !graded) return std::unexpected(graded.error());
  if (!scoped)
    if (auto varied = verifier.variations(); !varied) return std::unexpected(varied.error());
  verifier.scaling();
  verifier.redundant_scenes();
  if (auto checked = verifier.oracle(); !checked) return std::unexpected(checked.error());
  TaskVerification& result = verifier.result();
  result.warnings = unused_declarations(task);
  if (std::any_of(result.oracle.begin(), result.oracle.end(), [](const OracleRow& r) { return !r.ok; }))
    result.oracle_hints.push_back(space_hint(task, options));
  std::erase(result.oracle_hints, std::string());
  return std::move(result);
}

}  // namespace grader::runner
