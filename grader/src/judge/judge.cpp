#include "judge/judge.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace grader::judge {
namespace {

using spec::Term;

const spec::Tolerance& tolerance_of(const spec::Task& task, Term term) {
  const spec::JudgedTerm* judged = task.judged(term);
  return judged ? judged->tolerance : task.tolerance;
}

bool fails(const Comparison& c, const spec::Tolerance& tolerance) {
  return c.non_finite > 0 || c.fail_fraction() > tolerance.max_fail_fraction;
}

// The largest |channel| of a reference render at a pixel, as the term contributes it.
float magnitude(const Image& image, std::size_t pixel) {
  const float* p = &image.rgba[pixel * 4];
  return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
}

// Whether a render holds Inf at a pixel, in some channel, and NaN in none.
bool holds_infinity(const Image& image, std::size_t pixel) {
  const float* p = &image.rgba[pixel * 4];
  const bool any_nan = std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2]);
  return !any_nan && (std::isinf(p[0]) || std::isinf(p[1]) || std::isinf(p[2]));
}

// Of the pixels in `mask`, the share where the reference render of `term` is (near) zero.
double share_where_zero(const Image& reference, const std::vector<std::uint8_t>& mask, float floor) {
  std::size_t in_mask = 0, zero = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    ++in_mask;
    if (!reference.covered[i] || magnitude(reference, i) <= floor) ++zero;
  }
  return in_mask ? static_cast<double>(zero) / static_cast<double>(in_mask) : 0.0;
}

// Classifies a wrong isolated comparison for the feedback.
std::string classify(const Comparison& c, const Image& reference, const Image& submission, float floor) {
  if (c.non_finite > 0) return "nan";
  bool any_light = false, any_negative = false;
  for (std::size_t i = 0; i < submission.pixel_count(); ++i) {
    if (!submission.covered[i]) continue;
    const float* p = &submission.rgba[i * 4];
    if (magnitude(submission, i) > floor) any_light = true;
    if (std::min({p[0], p[1], p[2]}) < -floor) any_negative = true;
  }
  if (any_negative) return "negative";
  bool reference_light = false;
  for (std::size_t i = 0; i < reference.pixel_count(); ++i)
    if (reference.covered[i] && magnitude(reference, i) > floor) reference_light = true;
  if (!any_light && reference_light) return "missing";
  if (any_light && !reference_light) return "unexpected";
  return "wrong";
}

// Every term right alone, the sum wrong, and no pair of terms to blame.
Finding combined_wrong(const std::string& setup) {
  Finding f;
  f.code = "combined.wrong";
  f.message = "Each lighting term is right on its own, but their sum is not what it should be.";
  f.hint = "Add the terms once each: colour = ambient + diffuse + specular.";
  f.scene = setup;
  return f;
}

}  // namespace

const PassRender* SetupRenders::find(const std::string& pass_name) const {
  for (const PassRender& render : passes)
    if (render.pass.name == pass_name) return &render;
  return nullptr;
}

std::vector<std::uint8_t> shared_nan_mask(const spec::Task& task, const SetupRenders& renders) {
  std::vector<std::vector<std::uint8_t>> masks;
  for (Term term : plan::lighting_terms(task))
    if (const PassRender* render = renders.find(spec::term_name(term)))
      masks.push_back(non_finite_mask(render->submission));
  std::vector<std::uint8_t> shared(masks.empty() ? 0 : masks.front().size(), 0);
  for (std::size_t i = 0; i < shared.size(); ++i) {
    int with_nan = 0;
    for (const auto& mask : masks) with_nan += mask[i];
    shared[i] = with_nan >= 2 ? 1 : 0;
  }
  return shared;
}

std::vector<bool> blame_shared_nan(const spec::Task& task, const std::vector<SetupRenders>& setups) {
  const std::vector<Term> terms = plan::lighting_terms(task);
  // Per term: the shared pixels where its own render holds Inf (and no NaN), and, of the shared
  // pixels where no render holds Inf, those where its reference is (near) zero.
  // Of the latter, also those where its reference alone is zero.
  std::vector<std::size_t> infinite(terms.size(), 0), zero(terms.size(), 0), alone(terms.size(), 0);
  std::size_t shared_total = 0, overflow_total = 0, nan_total = 0, ambiguous = 0;
  for (const SetupRenders& renders : setups) {
    const std::vector<std::uint8_t> shared = shared_nan_mask(task, renders);
    std::vector<const PassRender*> isolated(terms.size(), nullptr);
    for (std::size_t t = 0; t < terms.size(); ++t) isolated[t] = renders.find(spec::term_name(terms[t]));
    for (std::size_t i = 0; i < shared.size(); ++i) {
      if (!shared[i]) continue;
      ++shared_total;
      bool overflow = false;
      for (std::size_t t = 0; t < terms.size(); ++t) {
        if (isolated[t] == nullptr || !holds_infinity(isolated[t]->submission, i)) continue;
        ++infinite[t];
        overflow = true;
      }
      if (overflow) {
        ++overflow_total;
        continue;
      }
      ++nan_total;
      std::size_t zero_here = 0, which = 0;
      for (std::size_t t = 0; t < terms.size(); ++t) {
        if (isolated[t] == nullptr) continue;
        const Image& reference = isolated[t]->reference;
        if (reference.covered[i] && magnitude(reference, i) > tolerance_of(task, terms[t]).absolute) continue;
        ++zero[t];
        ++zero_here;
        which = t;
      }
      if (zero_here == 1) ++alone[which];
      if (zero_here >= 2) ++ambiguous;
    }
  }
  std::vector<bool> blamed(terms.size(), false);
  if (shared_total == 0) return blamed;
  // An overflow shows as Inf in the render of the term that made it, where its own coefficients
  // scale it, and as NaN (0 * Inf) in the renders of the others. Its own render may be NaN on
  // some of those pixels too, where a factor of its own is zero (a spot light's cone), so
  // those pixels are left to the rules below.
  for (std::size_t t = 0; t < terms.size(); ++t)
    blamed[t] = infinite[t] > 0 && 20 * infinite[t] >= overflow_total;
  if (nan_total == 0) return blamed;
  // NaN that no render holds as Inf: a pow of a negative base, say, where the highlight should
  // be dark. Blamed on the terms whose reference is zero on 95% of those pixels.
  std::vector<bool> by_zero(terms.size(), false);
  bool any = false;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    by_zero[t] = static_cast<double>(zero[t]) >= 0.95 * static_cast<double>(nan_total);
    any = any || by_zero[t];
  }
  // Else a clear majority: NaN spread over whole triangles (a per-vertex NaN is interpolated)
  // reaches pixels where the term that made it is lit, but far fewer than for any other term.
  // Pixels where two terms' references are both zero (a light from behind) cannot tell them
  // apart, so only those where one alone is zero are counted.
  if (!any) {
    const auto most = static_cast<std::size_t>(std::max_element(alone.begin(), alone.end()) - alone.begin());
    const bool clear = 2 * alone[most] > nan_total - ambiguous &&
                       std::all_of(alone.begin(), alone.end(),
                                   [&](std::size_t z) { return z == alone[most] || 4 * z <= alone[most]; });
    if (clear) {
      for (std::size_t t = 0; t < terms.size(); ++t) by_zero[t] = alone[t] == alone[most];
      any = true;
    }
  }
  // Else, beside an overflow, that NaN is the overflow's too (it crossed a zero factor of the
  // term that made it); with no overflow to follow, no term can be told apart: all are blamed.
  const bool overflowed = std::find(blamed.begin(), blamed.end(), true) != blamed.end();
  for (std::size_t t = 0; t < terms.size(); ++t) blamed[t] = blamed[t] || (any ? by_zero[t] : !overflowed);
  return blamed;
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
                           const std::vector<bool>* nan_blame) {
  SetupJudgement out;
  out.label = renders.label;
  const PassRender* full = renders.find("full");
  const PassRender* dark = renders.find("dark");
  const std::vector<Term> terms = plan::lighting_terms(task);

  // Geometry: where the object lands, from the full render's coverage.
  const spec::Tolerance& geometry_tolerance = tolerance_of(task, Term::geometry);
  const CoverageComparison coverage =
      compare_coverage(full->reference, full->submission, geometry_tolerance.edge_radius);
  const bool geometry_wrong = coverage.mismatch_fraction() > geometry_tolerance.max_fail_fraction;
  if (task.judged(Term::geometry)) {
    TermCheck check{Term::geometry, geometry_wrong ? Status::wrong : Status::ok, {}, "misplaced", {}};
    check.comparison.compared = coverage.union_covered;
    check.comparison.failed = coverage.mismatched;
    if (coverage.worst_pixel) {
      const auto [x, y] = *coverage.worst_pixel;
      check.comparison.worst =
          PixelReport{x, y, full->reference.rgb(x, y), full->submission.rgb(x, y), 1.0f, 0.0f};
    }
    out.terms.push_back(check);
  }
  if (geometry_wrong) {
    // Lighting cannot be judged on an object that is somewhere else.
    for (Term term : terms) out.terms.push_back({term, Status::untested, {}, "", {}});
    return out;
  }

  const std::vector<std::uint8_t> shared = shared_nan_mask(task, renders);
  const std::vector<bool> blamed_for_shared = nan_blame ? *nan_blame : blame_shared_nan(task, {renders});

  // The dark pass: every term off. Light here is light that no uniform controls; it is
  // subtracted before the terms are judged so it is not blamed on every term at once.
  {
    CompareInputs inputs{&dark->reference,
                         &dark->submission,
                         &dark->tolerance(task.tolerance, false),
                         task.tolerance.edge_radius,
                         ValueMode::contribution,
                         nullptr,
                         nullptr,
                         &shared};
    inputs.view = &dark->view(inputs.mode, nullptr);
    out.dark = compare(inputs);
    out.uncontrolled_light =
        out.dark.failed > out.dark.non_finite && out.dark.fail_fraction() > task.tolerance.max_fail_fraction;
  }

  for (std::size_t t = 0; t < terms.size(); ++t) {
    const Term term = terms[t];
    const PassRender* render = renders.find(spec::term_name(term));
    const spec::Tolerance& tolerance = tolerance_of(task, term);
    CompareInputs inputs{&render->reference, &render->submission, &render->tolerance(tolerance, true),
                         tolerance.edge_radius, ValueMode::contribution};
    if (out.uncontrolled_light) {
      inputs.reference_base = &dark->reference;
      inputs.submission_base = &dark->submission;
    }
    inputs.view = &render->view(inputs.mode, inputs.reference_base);
    if (!blamed_for_shared[t]) inputs.ignore = &shared;
    TermCheck check{term, Status::ok, compare(inputs), "", {}};
    if (fails(check.comparison, tolerance)) {
      check.status = Status::wrong;
      check.how = classify(check.comparison, render->reference, render->submission, tolerance.absolute);
    }
    out.terms.push_back(std::move(check));
  }

  // The full render, as a viewer sees it.
  const std::vector<float>& full_tolerance = full->tolerance(task.tolerance, true);
  // Light that no uniform controls is its own finding; it is taken out of the sums as well, so
  // it is not blamed on a term through them.
  const Image* reference_base = out.uncontrolled_light ? &dark->reference : nullptr;
  const Image* submission_base = out.uncontrolled_light ? &dark->submission : nullptr;
  {
    CompareInputs inputs{&full->reference,   &full->submission, &full_tolerance, task.tolerance.edge_radius,
                         ValueMode::display, reference_base,    submission_base};
    inputs.view = &full->view(inputs.mode, reference_base);
    out.full = compare(inputs);
  }
  out.full_ok = !fails(out.full, task.tolerance);
  const bool every_term_ok = std::all_of(out.terms.begin(), out.terms.end(),
                                         [](const TermCheck& c) { return c.status != Status::wrong; });
  if (out.full_ok || !every_term_ok || terms.size() < 2) {
    if (!out.full_ok && every_term_ok) out.findings.push_back(combined_wrong(renders.label));
    return out;
  }

  // Every term is right alone but the sum is wrong: a term is negative where it should be
  // zero and hides when alone (docs/judging.md section 3). Pairs of terms tell which one.
  bool explained = false;
  for (std::size_t a = 0; a < terms.size(); ++a) {
    for (std::size_t b = a + 1; b < terms.size(); ++b) {
      const plan::Pass pair = plan::pair_pass(terms[a], terms[b]);
      const PassRender* render = renders.find(pair.name);
      if (render == nullptr) {
        out.pairs_wanted.push_back(pair);
        continue;
      }
      CompareInputs inputs{&render->reference,
                           &render->submission,
                           &render->tolerance(task.tolerance, true),
                           task.tolerance.edge_radius,
                           ValueMode::display,
                           reference_base,
                           submission_base};
      inputs.view = &render->view(inputs.mode, reference_base);
      const Comparison c = compare(inputs);
      if (!fails(c, task.tolerance)) continue;
      explained = true;
      auto check_of = [&](std::size_t t) -> TermCheck& {
        return *std::find_if(out.terms.begin(), out.terms.end(),
                             [&](const TermCheck& tc) { return tc.term == terms[t]; });
      };
      // Blame the term whose own reference is zero where the pair goes wrong.
      bool blamed = false;
      for (auto [culprit, partner] : {std::pair{a, b}, std::pair{b, a}}) {
        const Image& reference = renders.find(spec::term_name(terms[culprit]))->reference;
        const Image& partner_reference = renders.find(spec::term_name(terms[partner]))->reference;
        const float floor = task.tolerance.absolute;
        if (share_where_zero(reference, c.failing, floor) >= 0.5 &&
            share_where_zero(partner_reference, c.failing, floor) < 0.5) {
          blamed = true;
          TermCheck& check = check_of(culprit);
          if (check.status == Status::wrong) continue;
          check.status = Status::wrong;
          check.how = "hidden_negative";
          check.partner = terms[partner];
          check.comparison = c;
        }
      }
      if (blamed) continue;
      // Neither term hides a negative part: the two are wrong only together (one uses the
      // other's uniforms, say uKd with uLightSpecular, which no render of one term alone
      // switches on). Both are blamed, each naming the other.
      for (auto [one, other] : {std::pair{a, b}, std::pair{b, a}}) {
        TermCheck& check = check_of(one);
        if (check.status == Status::wrong) continue;
        check.status = Status::wrong;
        check.how = "wrong_together";
        check.partner = terms[other];
        check.comparison = c;
      }
    }
  }
  if (out.pairs_wanted.empty() && !explained) {
    out.findings.push_back(combined_wrong(renders.label));
  }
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
      const std::vector<float> tolerance_pixels = tolerance_image(*mistake, tolerance);
      CompareInputs inputs{mistake, submission, &tolerance_pixels, tolerance.edge_radius,
                           ValueMode::contribution};
      inputs.nan_matches_nan = true;
      const Comparison c = compare(inputs);
      fraction = c.fail_fraction();
      // Coverage must agree too: compare() looks only where both cover.
      fraction = std::max(fraction,
                          compare_coverage(*mistake, *submission, tolerance.edge_radius).mismatch_fraction());
    }
    if (fraction > tolerance.max_fail_fraction) return std::nullopt;
    worst = std::max(worst, fraction);
  }
  if (pairs.empty()) return std::nullopt;
  return 1.0 - worst;
}

double picture_agreement(const spec::Task& task,
                         const std::vector<std::pair<const Image*, const Image*>>& pairs) {
  // The mean over the setups, not the worst: where a second mistake spoils one scene for
  // every candidate alike, the other scenes still tell the candidates apart.
  double sum = 0;
  for (const auto& [submission, mistake] : pairs) {
    const std::vector<float> tolerance = tolerance_image(*mistake, task.tolerance);
    CompareInputs inputs{mistake, submission, &tolerance, task.tolerance.edge_radius, ValueMode::display};
    inputs.nan_matches_nan = true;
    const double coverage =
        compare_coverage(*mistake, *submission, task.tolerance.edge_radius).mismatch_fraction();
    sum += std::max(compare(inputs).fail_fraction(), coverage);
  }
  return pairs.empty() ? 0.0 : 1.0 - sum / static_cast<double>(pairs.size());
}

Judgement combine(const spec::Task& task, const std::vector<SetupJudgement>& setups) {
  Judgement out;
  // Terms wrong by their own renders somewhere. Two terms wrong only together, where one of
  // them is wrong alone in another scene, are explained by that one: the other is not blamed.
  std::set<Term> wrong_alone;
  for (const SetupJudgement& setup : setups)
    for (const TermCheck& check : setup.terms)
      if (check.status == Status::wrong && check.how != "wrong_together") wrong_alone.insert(check.term);
  auto explained_elsewhere = [&](const TermCheck& check) {
    return check.how == "wrong_together" && check.partner && wrong_alone.contains(*check.partner) &&
           !wrong_alone.contains(check.term);
  };
  for (const spec::JudgedTerm& judged : task.terms) {
    TermVerdict verdict;
    verdict.term = judged.term;
    verdict.tolerance = judged.tolerance;
    const TermCheck* worst = nullptr;
    const SetupJudgement* worst_setup = nullptr;
    for (const SetupJudgement& setup : setups) {
      for (const TermCheck& check : setup.terms) {
        if (check.term != judged.term || check.status == Status::untested) continue;
        ++verdict.setups_judged;
        if (explained_elsewhere(check)) continue;
        verdict.fail_fraction = std::max(verdict.fail_fraction, check.comparison.fail_fraction());
        if (check.status != Status::wrong) continue;
        ++verdict.setups_wrong;
        verdict.non_finite += check.comparison.non_finite;
        const bool worse =
            worst == nullptr || check.comparison.fail_fraction() > worst->comparison.fail_fraction();
        if (worse) {
          worst = &check;
          worst_setup = &setup;
        }
      }
    }
    if (verdict.setups_judged == 0)
      verdict.status = Status::untested;
    else
      verdict.status = verdict.setups_wrong ? Status::wrong : Status::ok;
    if (worst != nullptr) {
      verdict.worst_setup = worst_setup->label;
      verdict.fail_fraction = worst->comparison.fail_fraction();
      // A NaN or Inf pixel is beyond any tolerance: the excess is unbounded.
      verdict.worst_excess = worst->comparison.non_finite ? std::numeric_limits<float>::infinity()
                                                          : worst->comparison.worst_excess;
      verdict.worst_non_finite = worst->comparison.non_finite;
      verdict.pixel =
          worst->comparison.non_finite ? worst->comparison.first_non_finite : worst->comparison.worst;
      verdict.how = worst->how;
      verdict.partner = worst->partner;
    }
    out.terms.push_back(verdict);
  }

  for (const TermVerdict& verdict : out.terms)
    if (verdict.status == Status::wrong) out.findings.push_back(term_finding(verdict));

  // Light that no uniform controls: one finding, on the first setup that shows it.
  for (const SetupJudgement& setup : setups) {
    if (!setup.uncontrolled_light) continue;
    Finding f;
    f.severity = Severity::error;
    // Constant light is what the emission or the ambient term adds; a task without them blames the first term
    // it judges, which is as wrong in its own renders as ambient would be. The term's status
    // says so too, so the report never blames a term it calls ok.
    std::optional<Term> blamed;
    if (task.judged(Term::emission))
      blamed = Term::emission;  // light of its own, which the task asks for
    else if (task.judged(Term::ambient))
      blamed = Term::ambient;
    for (const TermVerdict& v : out.terms)
      if (!blamed && v.term != Term::geometry && v.status != Status::untested) blamed = v.term;
    for (TermVerdict& v : out.terms)
      if (blamed && v.term == *blamed && v.status == Status::ok) v.status = Status::wrong;
    f.term = blamed ? spec::term_name(*blamed) : "";
    f.code = "light.uncontrolled";
    f.message =
        "Your shader adds light that no uniform controls: with every material coefficient and "
        "light intensity set to zero, the object is still lit.";
    f.hint =
        "Build every term from the uniforms (ambient is uKa * uLightAmbient) instead of fixed "
        "numbers.";
    f.scene = setup.label;
    if (setup.dark.worst) {
      f.pixel = std::array<int, 2>{setup.dark.worst->x, setup.dark.worst->y};
      f.expected = setup.dark.worst->expected;
      f.actual = setup.dark.worst->actual;
    }
    out.findings.push_back(f);
    break;
  }
  bool combined_reported = false;
  for (const SetupJudgement& setup : setups)
    for (const Finding& f : setup.findings) {
      if (f.code == "combined.wrong") {
        if (combined_reported) continue;
        combined_reported = true;
      }
      out.findings.push_back(f);
    }

  out.passed = std::none_of(out.terms.begin(), out.terms.end(),
                            [](const TermVerdict& v) { return v.status != Status::ok; }) &&
               std::none_of(out.findings.begin(), out.findings.end(),
                            [](const Finding& f) { return f.severity == Severity::error; });
  return out;
}

}  // namespace grader::judge
