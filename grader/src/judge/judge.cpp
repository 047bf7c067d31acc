// Verdicts per setup and over all setups: judge_setup and combine apply the judging rules
// (judge/rules.h) in the order of docs/judging.md section 8; the shared NaN's blame is in
// judge/nan_blame.cpp.
#include "judge/judge.h"

#include <algorithm>
#include <set>

#include "judge/rules.h"

namespace grader::judge {

using spec::Term;

const PassRender* SetupRenders::find(const std::string& pass_name) const {
  for (const PassRender& render : passes)
    if (render.pass.name == pass_name) return &render;
  return nullptr;
}

const std::vector<float>& PassRender::tolerance(const spec::Tolerance& spec, bool with_sensitivity) const {
  for (const KeptTolerance& kept : kept_tolerances_)
    if (kept.absolute == spec.absolute && kept.sensitivity == spec.sensitivity &&
        kept.with_sensitivity == with_sensitivity)
      return kept.pixels;
  kept_tolerances_.push_back(
      {spec.absolute, spec.sensitivity, with_sensitivity,
       tolerance_image(reference, spec, with_sensitivity ? sensitivity : std::vector<float>{})});
  return kept_tolerances_.back().pixels;
}

const ReferenceView& PassRender::view(ValueMode mode, const Image* base) const {
  for (const KeptView& kept : kept_views_)
    if (kept.mode == mode && kept.with_base == (base != nullptr)) return kept.view;
  kept_views_.push_back({mode, base != nullptr, prepare_reference(reference, base, mode)});
  return kept_views_.back().view;
}

SetupJudgement judge_setup(const spec::Task& task, const SetupRenders& renders,
                           const std::vector<bool>* nan_blame, const std::vector<std::uint8_t>* shared_given) {
  SetupJudgement out;
  out.name = renders.name;
  const std::vector<Term> terms = plan::lighting_terms(task);

  // 1. Geometry first: lighting cannot be judged on an object that is somewhere else.
  const TermCheck geometry = judge_geometry(task, *renders.find("full"));
  if (task.judged(Term::geometry)) out.terms.push_back(geometry);
  if (geometry.status == Status::wrong) {
    for (Term term : terms) out.terms.push_back({term, Status::untested, {}, TermFault::wrong, {}, {}, {}});
    return out;
  }

  // 2. The dark pass. Its light, when there is some, is subtracted from every render below so
  // that it is not blamed on every term at once.
  const std::vector<std::uint8_t> made = shared_given ? std::vector<std::uint8_t>() : shared_nan_mask(task, renders);
  const std::vector<std::uint8_t>& shared = shared_given ? *shared_given : made;
  const PassRender& dark = *renders.find("dark");
  const DarkPassVerdict dark_verdict = judge_dark_pass(task, dark, shared);
  out.dark = dark_verdict.comparison;
  out.uncontrolled_light = dark_verdict.uncontrolled_light;
  const PassRender* base = out.uncontrolled_light ? &dark : nullptr;

  // 3. Each term alone, leaving out the shared NaN not blamed on it.
  // A render judged less the held render (plan::base_pass) has the dark light taken away already
  // (plan::keeps_dark_light).
  const std::vector<bool> blamed = nan_blame ? *nan_blame : blame_shared_nan(task, {renders});
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const PassRender& render = *renders.find(spec::term_name(terms[t]));
    out.terms.push_back(judge_term(task, terms[t], render, plan::keeps_dark_light(task, render.pass) ? base : nullptr,
                                   blamed[t] ? nullptr : &shared));
  }
  // A term held in the shader shows in the render of the term that no uniform switches off.
  if (const std::optional<Term> unswitched = spec::unswitched_term(task)) {
    const auto u = static_cast<std::size_t>(std::find(terms.begin(), terms.end(), *unswitched) - terms.begin());
    blame_unswitched_leaks(task, renders, u < terms.size() && !blamed[u] ? &shared : nullptr, out.terms);
  }

  // 4. The full picture; when only it is wrong, the pairs of terms tell which term hides there.
  out.full = judge_full_picture(task, *renders.find("full"), base);
  out.full_ok = !fails(out.full, task.tolerance);
  const bool every_term_ok = std::all_of(out.terms.begin(), out.terms.end(),
                                         [](const TermCheck& c) { return c.status != Status::wrong; });
  if (out.full_ok || !every_term_ok) return out;
  const bool explained =
      terms.size() >= 2 && blame_hidden_terms_with_pairs(task, renders, base, out.terms, out.pairs_wanted);
  if (out.pairs_wanted.empty() && !explained) out.findings.push_back(combined_wrong(renders.name));
  return out;
}

std::optional<double> mistake_agreement(const spec::Task& task, Term term,
                                        const std::vector<std::pair<const Image*, const Image*>>& pairs) {
  const spec::Tolerance& tolerance = tolerance_of(task, term);
  double worst = 0;
  for (const auto& [submission, mistake] : pairs) {
    double fraction = 0;
    if (term == Term::geometry) {
      fraction = compare_coverage(*mistake, *submission, tolerance.edge_radius).mismatch_fraction();
    } else {
      CompareInputs inputs{mistake, submission, nullptr, tolerance.edge_radius, ValueMode::contribution};
      inputs.uniform_tolerance = uniform_tolerance(tolerance);
      inputs.nan_matches_nan = true;
      // Only whether it fails by more than the tolerance allows, and by how much when it does not.
      inputs.give_up_above = tolerance.max_fail_fraction;
      // Coverage must agree too (compare() looks only where both cover); it is the cheaper, so first.
      fraction = compare_coverage(*mistake, *submission, tolerance.edge_radius).mismatch_fraction();
      if (fraction > tolerance.max_fail_fraction) return std::nullopt;
      const Comparison c = compare(inputs);
      fraction = std::max(fraction, c.fail_fraction());
    }
    if (fraction > tolerance.max_fail_fraction) return std::nullopt;
    worst = std::max(worst, fraction);
  }
  if (pairs.empty()) return std::nullopt;
  return 1.0 - worst;
}

PictureAgreement picture_agreement(const spec::Task& task,
                                   const std::vector<std::pair<const Image*, const Image*>>& pairs) {
  // The mean over the setups, not the worst: where a second mistake spoils one scene for
  // every candidate alike, the other scenes still tell the candidates apart.
  double sum = 0;
  bool matches = !pairs.empty();
  std::size_t setups_matching = 0;
  for (const auto& [submission, mistake] : pairs) {
    CompareInputs inputs{mistake, submission, nullptr, task.tolerance.edge_radius, ValueMode::display};
    inputs.uniform_tolerance = uniform_tolerance(task.tolerance);
    inputs.nan_matches_nan = true;
    const double coverage =
        compare_coverage(*mistake, *submission, task.tolerance.edge_radius).mismatch_fraction();
    const Comparison c = compare(inputs);
    sum += std::max(c.fail_fraction(), coverage);
    if (fails(c, task.tolerance) || coverage > task.tolerance.max_fail_fraction)
      matches = false;
    else
      ++setups_matching;
  }
  return {pairs.empty() ? 0.0 : 1.0 - sum / static_cast<double>(pairs.size()), matches, setups_matching};
}

Judgement combine(const spec::Task& task, const std::vector<SetupJudgement>& setups) {
  Judgement out;
  // A term wrong only together with one that is wrong alone elsewhere is explained by that one.
  const std::set<Term> wrong_alone = terms_wrong_alone(setups);
  // Each term over all setups: wrong in any, shown where a person sees it best.
  std::set<std::string> hard_scenes;
  for (const spec::Scene& scene : task.scenes)
    if (scene.hard) hard_scenes.insert(scene.name);
  for (const spec::JudgedTerm& judged : task.terms)
    out.terms.push_back(judge_term_over_setups(judged, setups, wrong_alone, hard_scenes));
  // A term whose strength each student picks ([interface] free) is right when it is wrong by one
  // factor alone, the same in every setup where it is wrong (docs/judging.md section 13).
  for (TermVerdict& verdict : out.terms) {
    const std::optional<spec::Role> strength = spec::coefficient_role(verdict.term);
    if (strength && task.interface.is_free(*strength) && verdict.status == Status::wrong &&
        verdict.how == TermFault::wrong && verdict.scale) {
      verdict.status = Status::ok;
      verdict.how = TermFault::chosen;
    }
  }
  for (const TermVerdict& verdict : out.terms) {
    if (verdict.status == Status::wrong) out.findings.push_back(term_finding(task, verdict));
    if (verdict.how == TermFault::chosen) out.findings.push_back(chosen_finding(task, verdict));
  }
  // Light that no uniform controls: one finding, on the first setup that shows it.
  if (std::optional<Finding> light = blame_uncontrolled_light(task, setups, out.terms))
    out.findings.push_back(std::move(*light));
  // The setups' findings, with one combined.wrong however many setups show it.
  add_setup_findings(setups, out.findings);
  out.passed = passes(out);
  return out;
}

bool passes(const Judgement& judgement) {
  return std::none_of(judgement.terms.begin(), judgement.terms.end(),
                      [](const TermVerdict& v) { return v.status != Status::ok; }) &&
         std::none_of(judgement.findings.begin(), judgement.findings.end(),
                      [](const Finding& f) { return f.severity == Severity::error; });
}

}  // namespace grader::judge
