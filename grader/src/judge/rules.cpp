// The judging rules, one function each (rules.h states their contracts; docs/judging.md
// section 8 the reasons).
#include "judge/rules.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace grader::judge {
namespace {

using spec::Term;

// Of the pixels in `mask`, the share where a reference render is (near) zero.
double share_where_zero(const Image& reference, const std::vector<std::uint8_t>& mask, float floor) {
  std::size_t in_mask = 0, zero = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    ++in_mask;
    if (!reference.covered[i] || magnitude(reference, i) <= floor) ++zero;
  }
  return in_mask ? static_cast<double>(zero) / static_cast<double>(in_mask) : 0.0;
}

TermCheck& check_of(std::vector<TermCheck>& checks, Term term) {
  return *std::find_if(checks.begin(), checks.end(),
                       [&](const TermCheck& check) { return check.term == term; });
}

// Makes a term that was right alone wrong through a pair, naming its partner.
void blame_in_pair(TermCheck& check, TermFault how, Term partner, const Comparison& pair) {
  if (check.status == Status::wrong) return;
  check.status = Status::wrong;
  check.how = how;
  check.partner = partner;
  check.comparison = pair;
}

// The pair (a, b) is wrong: blames the term that hides a negative part (hides_negative), if
// either does. Returns whether one did.
bool blame_hidden_negative(const spec::Task& task, const SetupRenders& renders, Term a, Term b,
                           const Comparison& pair, std::vector<TermCheck>& checks) {
  bool blamed = false;
  for (auto [culprit, partner] : {std::pair{a, b}, std::pair{b, a}}) {
    const Image& reference = renders.find(spec::term_name(culprit))->reference;
    const Image& partner_reference = renders.find(spec::term_name(partner))->reference;
    if (!hides_negative(reference, partner_reference, pair.failing, task.tolerance.absolute)) continue;
    blamed = true;
    blame_in_pair(check_of(checks, culprit), TermFault::hidden_negative, partner, pair);
  }
  return blamed;
}

// The pair (a, b) is wrong and neither term hides a negative part: the two are wrong only
// together (one uses the other's uniforms, say uKd with uLightSpecular, which no render of one
// term alone switches on). Both are blamed, each naming the other.
void blame_wrong_together(Term a, Term b, const Comparison& pair, std::vector<TermCheck>& checks) {
  for (auto [one, other] : {std::pair{a, b}, std::pair{b, a}})
    blame_in_pair(check_of(checks, one), TermFault::wrong_together, other, pair);
}

// Takes `check`, the term's worst wrong check so far, from `setup` into the verdict.
void take_worst(TermVerdict& verdict, const TermCheck& check, const SetupJudgement& setup) {
  verdict.worst_setup = setup.name;
  verdict.fail_fraction = check.comparison.fail_fraction();
  // A NaN or Inf pixel is beyond any tolerance: the excess is unbounded.
  verdict.worst_excess =
      check.comparison.non_finite ? std::numeric_limits<float>::infinity() : check.comparison.worst_excess;
  verdict.worst_non_finite = check.comparison.non_finite;
  verdict.pixel = check.comparison.non_finite ? check.comparison.first_non_finite : check.comparison.worst;
  verdict.how = check.how;
  verdict.partner = check.partner;
  verdict.scale = check.scale;
  verdict.bias = check.bias;
}

// How a term is off in one setup where it was judged, for partial credit (report/score.cpp):
// right there when its check is ok or explained elsewhere. The share of failing pixels is over
// the term's support (the pixels where the reference shows it), so a highlight is not diluted
// by the rest of the object, but counts every failing pixel, so light where the term should be
// dark counts too (a diffuse term below zero on the unlit side, which is outside the support).
SetupFigures figures_in(const TermCheck& check, const spec::SetupName& setup,
                        const std::set<Term>& wrong_alone) {
  SetupFigures out;
  out.setup = setup;
  out.dark = !check.comparison.submission_shows;
  if (check.status != Status::wrong || explained_elsewhere(check, wrong_alone)) return out;
  const Comparison& c = check.comparison;
  out.wrong = true;
  // No figure of the term alone measures these: its render has NaN or Inf, it is dark where it
  // should be lit, or it is wrong only beside another term (the comparison is the pair's).
  out.lost = c.non_finite > 0 || check.how == TermFault::missing || check.how == TermFault::wrong_together ||
             check.how == TermFault::hidden_negative;
  const std::size_t of = c.support > 0 ? c.support : c.compared;
  out.share = of > 0 ? std::min(1.0, static_cast<double>(c.failed) / static_cast<double>(of)) : 0.0;
  const std::size_t finite = c.failed - c.non_finite;
  out.error = finite > 0 ? c.relative_error / static_cast<double>(finite) : 0.0;
  return out;
}

// The term that light no uniform controls is blamed on, if any.
std::optional<Term> uncontrolled_light_term(const spec::Task& task,
                                            const std::vector<TermVerdict>& verdicts) {
  // Constant light is what the emission or the ambient term adds; a task without them blames
  // the first term it judges, which is as wrong in its own renders as ambient would be.
  if (task.judged(Term::emission)) return Term::emission;  // light of its own, which the task asks for
  if (task.judged(Term::ambient)) return Term::ambient;
  for (const TermVerdict& v : verdicts)
    if (v.term != Term::geometry && v.status != Status::untested) return v.term;
  return std::nullopt;
}

}  // namespace

const spec::Tolerance& tolerance_of(const spec::Task& task, Term term) {
  const spec::JudgedTerm* judged = task.judged(term);
  return judged ? judged->tolerance : task.tolerance;
}

namespace {

// fails() without the bias: an error some pixels show beyond tolerance.
bool fails_at_pixels(const Comparison& c, const spec::Tolerance& tolerance) {
  if (c.non_finite > 0 || c.fail_fraction() > tolerance.max_fail_fraction) return true;
  // Where the term lives: a highlight covers far less than max_fail_fraction of most objects.
  const bool in_support =
      c.failed_in_support >= kMinFailingPixels &&
      static_cast<double>(c.failed_in_support) > tolerance.max_fail_fraction * static_cast<double>(c.support);
  return in_support || c.largest_far_cluster >= kMinFailingPixels;
}

}  // namespace

bool fails(const Comparison& c, const spec::Tolerance& tolerance) {
  return fails_at_pixels(c, tolerance) || biased(c, tolerance);
}

bool biased(const Comparison& c, const spec::Tolerance& tolerance) {
  return c.bias_pixels >= kMinBiasPixels && std::abs(c.bias) >= kBiasShare && c.bias_agreeing >= kBiasAgreeing &&
         c.bias_mean >= tolerance.absolute / 10;
}

float magnitude(const Image& image, std::size_t pixel) {
  const float* p = &image.rgba[pixel * 4];
  return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
}

TermCheck judge_geometry(const spec::Task& task, const PassRender& full) {
  const spec::Tolerance& tolerance = tolerance_of(task, Term::geometry);
  const CoverageComparison coverage =
      compare_coverage(full.reference, full.submission, tolerance.edge_radius);
  const bool wrong = coverage.mismatch_fraction() > tolerance.max_fail_fraction;
  TermCheck check{Term::geometry, wrong ? Status::wrong : Status::ok, {}, TermFault::misplaced, {}, {}, {}};
  check.comparison.compared = coverage.union_covered;
  check.comparison.failed = coverage.mismatched;
  if (coverage.worst_pixel) {
    const auto [x, y] = *coverage.worst_pixel;
    check.comparison.worst =
        PixelReport{x, y, full.reference.rgb(x, y), full.submission.rgb(x, y), 1.0f, 0.0f};
  }
  return check;
}

DarkPassVerdict judge_dark_pass(const spec::Task& task, const PassRender& dark,
                                const std::vector<std::uint8_t>& shared) {
  CompareInputs inputs{&dark.reference,
                       &dark.submission,
                       &dark.tolerance(task.tolerance, false),
                       task.tolerance.edge_radius,
                       ValueMode::contribution,
                       nullptr,
                       nullptr,
                       &shared};
  inputs.view = &dark.view(inputs.mode, nullptr);
  DarkPassVerdict verdict;
  verdict.comparison = compare(inputs);
  const Comparison& c = verdict.comparison;
  verdict.uncontrolled_light =
      c.failed > c.non_finite && c.fail_fraction() > task.tolerance.max_fail_fraction;
  return verdict;
}

TermCheck judge_term(const spec::Task& task, Term term, const PassRender& render, const PassRender* base,
                     const std::vector<std::uint8_t>* ignore) {
  const spec::Tolerance& tolerance = tolerance_of(task, term);
  CompareInputs inputs{&render.reference, &render.submission, &render.tolerance(tolerance, true),
                       tolerance.edge_radius, ValueMode::contribution};
  if (base != nullptr) {
    inputs.reference_base = &base->reference;
    inputs.submission_base = &base->submission;
  }
  inputs.view = &render.view(inputs.mode, inputs.reference_base);
  inputs.ignore = ignore;
  inputs.visible_floor = tolerance.absolute;
  TermCheck check{term, Status::ok, compare(inputs), TermFault::wrong, {}, {}, {}};
  if (fails(check.comparison, tolerance)) {
    check.status = Status::wrong;
    check.how =
        classify_wrong_term(check.comparison, render.reference, render.submission, tolerance.absolute);
    if (check.how == TermFault::wrong && base == nullptr) check.scale = term_scale(task, term, render, ignore);
    if (!fails_at_pixels(check.comparison, tolerance)) check.bias = check.comparison.bias;
  }
  return check;
}

namespace {

// Solves the small system a x = b (n <= 4) by Gaussian elimination with partial pivoting;
// nullopt when it is singular.
std::optional<std::vector<double>> solve(std::vector<std::vector<double>> a, std::vector<double> b) {
  const std::size_t n = b.size();
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    for (std::size_t row = col + 1; row < n; ++row)
      if (std::abs(a[row][col]) > std::abs(a[pivot][col])) pivot = row;
    if (std::abs(a[pivot][col]) < 1e-12) return std::nullopt;
    std::swap(a[col], a[pivot]);
    std::swap(b[col], b[pivot]);
    for (std::size_t row = col + 1; row < n; ++row) {
      const double f = a[row][col] / a[col][col];
      for (std::size_t k = col; k < n; ++k) a[row][k] -= f * a[col][k];
      b[row] -= f * b[col];
    }
  }
  std::vector<double> x(n);
  for (std::size_t i = n; i-- > 0;) {
    double sum = b[i];
    for (std::size_t k = i + 1; k < n; ++k) sum -= a[i][k] * x[k];
    x[i] = sum / a[i][i];
  }
  return x;
}

bool finite_covered(const Image& image, std::size_t i) {
  return image.covered[i] && image.finite_at(i);
}

}  // namespace

LeastSquares least_squares(const Image& reference, const Image& submission, const std::vector<std::uint8_t>* ignore) {
  LeastSquares out;
  for (std::size_t i = 0; i < reference.pixel_count() && i < submission.pixel_count(); ++i) {
    if ((ignore != nullptr && (*ignore)[i]) || !finite_covered(reference, i) || !finite_covered(submission, i))
      continue;
    for (std::size_t c = 0; c < 3; ++c) {
      const double r = reference.rgba[i * 4 + c], s = submission.rgba[i * 4 + c];
      out.rr += r * r, out.rs += r * s, out.ss += s * s;
    }
  }
  return out;
}

bool matches_scaled(const spec::Task& task, Term term, const Image& reference, float factor, const Image& submission,
                    const std::vector<float>& sensitivity, const std::vector<std::uint8_t>* ignore) {
  Image scaled = reference;
  for (std::size_t i = 0; i < scaled.pixel_count(); ++i)
    for (std::size_t c = 0; c < 3; ++c) scaled.rgba[i * 4 + c] *= factor;
  const spec::Tolerance& tolerance = tolerance_of(task, term);
  const std::vector<float> tolerance_pixels = tolerance_image(scaled, tolerance, sensitivity);
  CompareInputs inputs{&scaled, &submission, &tolerance_pixels, tolerance.edge_radius, ValueMode::contribution};
  inputs.ignore = ignore;
  inputs.visible_floor = tolerance.absolute;
  // More failing than the tolerance allows fails whatever else is found (fails_at_pixels).
  inputs.give_up_above = tolerance.max_fail_fraction;
  return !fails(compare(inputs), tolerance);
}

std::optional<float> term_scale(const spec::Task& task, Term term, const PassRender& render,
                                const std::vector<std::uint8_t>* ignore) {
  const LeastSquares fit = least_squares(render.reference, render.submission, ignore);
  if (fit.rr <= 0) return std::nullopt;
  const float factor = static_cast<float>(fit.factor());
  if (!std::isfinite(factor) || factor <= 0 || std::abs(factor - 1.0f) < 0.02f) return std::nullopt;
  if (!matches_scaled(task, term, render.reference, factor, render.submission, render.sensitivity, ignore))
    return std::nullopt;
  return factor;
}

namespace {

// The excess of the unswitched term's submission over its reference, fitted as the term itself
// and the other terms' references (`parts`) at `pixels`; what the fit kept and their shares.
struct LeakFit {
  std::vector<std::size_t> kept;  // of parts
  std::vector<double> share;      // of each kept part
  double own_share = 0;
  double own_norm = 0, excess_norm = 0;  // energy of the term's reference, and of the excess
};

// None when the fit's equations have no solution.
std::optional<LeakFit> fit_leaks(const PassRender& base, const std::vector<const Image*>& parts,
                                 const std::vector<std::size_t>& pixels) {
  LeakFit fit;
  std::vector<std::size_t>& kept = fit.kept;
  std::vector<double>& share = fit.share;
  double& own_share = fit.own_share;
  double& own_norm = fit.own_norm;
  double& excess_norm = fit.excess_norm;
  // The excess of the submission over the reference as a sum of other terms' references: least
  // squares over every pixel and channel, the terms with a share of at most 5% dropped. The
  // unswitched term's own reference is in the fit as well: an excess that is mostly the term
  // itself, brighter (a coefficient left out, a spot factor ignored), is its own error, not
  // another term's light.
  for (std::size_t k = 0; k < parts.size(); ++k) {
    double norm = 0;
    for (std::size_t i : pixels)
      for (std::size_t c = 0; c < 3; ++c) norm += std::abs(parts[k]->rgba[i * 4 + c]);
    if (norm > 0) kept.push_back(k);  // a term dark here cannot be in the excess
  }
  // The term's own reference joins the fit where it shows at all.
  for (std::size_t i : pixels)
    for (std::size_t c = 0; c < 3; ++c) {
      const double r = base.reference.rgba[i * 4 + c];
      const double e = base.submission.rgba[i * 4 + c] - r;
      own_norm += r * r;
      excess_norm += e * e;
    }
  const bool with_own = own_norm > 0;
  while (!kept.empty()) {
    std::vector<const Image*> basis;
    if (with_own) basis.push_back(&base.reference);
    for (std::size_t k : kept) basis.push_back(parts[k]);
    const std::size_t n = basis.size();
    std::vector<std::vector<double>> a(n, std::vector<double>(n, 0.0));
    std::vector<double> b(n, 0.0);
    for (std::size_t i : pixels)
      for (std::size_t c = 0; c < 3; ++c) {
        const double excess = base.submission.rgba[i * 4 + c] - base.reference.rgba[i * 4 + c];
        for (std::size_t j = 0; j < n; ++j) {
          const double pj = basis[j]->rgba[i * 4 + c];
          b[j] += pj * excess;
          for (std::size_t k = 0; k < n; ++k) a[j][k] += pj * basis[k]->rgba[i * 4 + c];
        }
      }
    const std::optional<std::vector<double>> x = solve(a, b);
    if (!x) return std::nullopt;
    const std::ptrdiff_t first = with_own ? 1 : 0;
    const auto weak = std::find_if(x->begin() + first, x->end(), [](double v) { return v <= 0.05; });
    if (weak == x->end()) {
      own_share = with_own ? x->front() : 0.0;
      share.assign(x->begin() + first, x->end());
      break;
    }
    kept.erase(kept.begin() + (weak - x->begin() - first));
  }
  return fit;
}

}  // namespace

bool blame_unswitched_leaks(const spec::Task& task, const SetupRenders& renders,
                            const std::vector<std::uint8_t>* ignore, std::vector<TermCheck>& checks) {
  const std::optional<Term> unswitched = spec::unswitched_term(task);
  if (!unswitched) return false;
  TermCheck& own = check_of(checks, *unswitched);
  if (own.status != Status::wrong) return false;
  const PassRender& base = *renders.find(spec::term_name(*unswitched));
  std::vector<Term> others;
  std::vector<const Image*> parts;
  // The candidates: the terms wrong in their own renders (the light held in the shader is missing
  // from the render that switches it on).
  for (const TermCheck& check : checks)
    if (check.term != Term::geometry && check.term != *unswitched && check.status == Status::wrong) {
      others.push_back(check.term);
      parts.push_back(&renders.find(spec::term_name(check.term))->reference);
    }
  // The pixels every render holds a finite value at.
  std::vector<std::size_t> pixels;
  for (std::size_t i = 0; i < base.reference.pixel_count(); ++i) {
    if (ignore != nullptr && (*ignore)[i]) continue;
    bool usable = finite_covered(base.reference, i) && finite_covered(base.submission, i);
    for (const Image* part : parts) usable = usable && finite_covered(*part, i);
    if (usable) pixels.push_back(i);
  }
  const std::optional<LeakFit> fit = fit_leaks(base, parts, pixels);
  if (!fit) return false;
  const std::vector<std::size_t>& kept = fit->kept;
  const std::vector<double>& share = fit->share;
  // How much of the excess the term itself, brighter or darker, accounts for: more than 5% of it
  // (in energy) is the term's own error.
  if (kept.empty() || fit->own_share * fit->own_share * fit->own_norm > 0.05 * fit->excess_norm) return false;
  // The unswitched term's render with those shares taken away must match its reference.
  Image rest = base.submission;
  for (std::size_t i = 0; i < rest.pixel_count(); ++i)
    for (std::size_t j = 0; j < kept.size(); ++j)
      for (std::size_t c = 0; c < 3; ++c)
        rest.rgba[i * 4 + c] -= static_cast<float>(share[j]) * parts[kept[j]]->rgba[i * 4 + c];
  const spec::Tolerance& tolerance = tolerance_of(task, *unswitched);
  CompareInputs inputs{&base.reference, &rest, &base.tolerance(tolerance, true), tolerance.edge_radius,
                       ValueMode::contribution};
  inputs.view = &base.view(inputs.mode, nullptr);
  inputs.ignore = ignore;
  inputs.visible_floor = tolerance.absolute;
  inputs.give_up_above = tolerance.max_fail_fraction;  // kept only when it passes
  const Comparison corrected = compare(inputs);
  if (fails(corrected, tolerance)) return false;
  own.status = Status::ok;
  own.comparison = corrected;
  own.scale.reset();
  for (std::size_t j : kept) {
    TermCheck& check = check_of(checks, others[j]);
    check.how = TermFault::not_switched;
    check.partner = *unswitched;
    check.scale.reset();
  }
  return true;
}

TermFault classify_wrong_term(const Comparison& c, const Image& reference, const Image& submission,
                              float floor) {
  if (c.non_finite > 0) return TermFault::nan;
  bool any_light = false, any_negative = false;
  for (std::size_t i = 0; i < submission.pixel_count(); ++i) {
    if (!submission.covered[i]) continue;
    const float* p = &submission.rgba[i * 4];
    if (magnitude(submission, i) > floor) any_light = true;
    if (std::min({p[0], p[1], p[2]}) < -floor) any_negative = true;
  }
  if (any_negative) return TermFault::negative;
  bool reference_light = false;
  for (std::size_t i = 0; i < reference.pixel_count(); ++i)
    if (reference.covered[i] && magnitude(reference, i) > floor) reference_light = true;
  if (!any_light && reference_light) return TermFault::missing;
  if (any_light && !reference_light) return TermFault::unexpected;
  return TermFault::wrong;
}

Comparison judge_full_picture(const spec::Task& task, const PassRender& render, const PassRender* base) {
  const Image* reference_base = base ? &base->reference : nullptr;
  const Image* submission_base = base ? &base->submission : nullptr;
  CompareInputs inputs{&render.reference,
                       &render.submission,
                       &render.tolerance(task.tolerance, true),
                       task.tolerance.edge_radius,
                       ValueMode::display,
                       reference_base,
                       submission_base};
  inputs.view = &render.view(inputs.mode, reference_base);
  inputs.visible_floor = task.tolerance.absolute;
  return compare(inputs);
}

bool blame_hidden_terms_with_pairs(const spec::Task& task, const SetupRenders& renders,
                                   const PassRender* base, std::vector<TermCheck>& checks,
                                   std::vector<plan::Pass>& wanted) {
  const std::vector<Term> terms = plan::lighting_terms(task);
  bool explained = false;
  for (std::size_t a = 0; a < terms.size(); ++a) {
    for (std::size_t b = a + 1; b < terms.size(); ++b) {
      plan::Pass pair = plan::pair_pass(terms[a], terms[b]);
      const PassRender* render = renders.find(pair.name);
      if (render == nullptr) {
        wanted.push_back(std::move(pair));
        continue;
      }
      // A pair judged less the held render (plan::base_pass) has the dark light taken away.
      const Comparison c = judge_full_picture(task, *render, plan::keeps_dark_light(task, pair) ? base : nullptr);
      if (!fails(c, task.tolerance)) continue;
      explained = true;
      if (!blame_hidden_negative(task, renders, terms[a], terms[b], c, checks))
        blame_wrong_together(terms[a], terms[b], c, checks);
    }
  }
  return explained;
}

bool hides_negative(const Image& reference, const Image& partner_reference,
                    const std::vector<std::uint8_t>& failing, float floor) {
  return share_where_zero(reference, failing, floor) >= 0.5 &&
         share_where_zero(partner_reference, failing, floor) < 0.5;
}

Finding combined_wrong(const spec::SetupName& setup) {
  Finding f;
  f.code = Rule::combined_wrong;
  f.message = "Each lighting term is right on its own, but their sum is not what it should be.";
  f.hint = "Add the terms once each: colour = ambient + diffuse + specular.";
  f.scene = setup;
  return f;
}

std::set<Term> terms_wrong_alone(const std::vector<SetupJudgement>& setups) {
  std::set<Term> wrong_alone;
  for (const SetupJudgement& setup : setups)
    for (const TermCheck& check : setup.terms)
      if (check.status == Status::wrong && check.how != TermFault::wrong_together)
        wrong_alone.insert(check.term);
  return wrong_alone;
}

bool explained_elsewhere(const TermCheck& check, const std::set<Term>& wrong_alone) {
  return check.how == TermFault::wrong_together && check.partner && wrong_alone.contains(*check.partner) &&
         !wrong_alone.contains(check.term);
}

// Whether the wrong check `a` (in setup `a_setup`) is a better one to show a person than `b`:
// an ordinary scene before a hard case, then the error seen more plainly (visible_error), then
// the larger share of failing pixels; the first of equals stays.
bool shows_better(const TermCheck& a, const SetupJudgement& a_setup, const TermCheck& b,
                  const SetupJudgement& b_setup, const std::set<std::string>& hard_scenes) {
  const bool a_hard = hard_scenes.contains(a_setup.name.scene),
             b_hard = hard_scenes.contains(b_setup.name.scene);
  if (a_hard != b_hard) return !a_hard;
  if (a.comparison.visible_error != b.comparison.visible_error)
    return a.comparison.visible_error > b.comparison.visible_error;
  return a.comparison.fail_fraction() > b.comparison.fail_fraction();
}

TermVerdict judge_term_over_setups(const spec::JudgedTerm& judged, const std::vector<SetupJudgement>& setups,
                                   const std::set<Term>& wrong_alone,
                                   const std::set<std::string>& hard_scenes) {
  TermVerdict verdict;
  verdict.term = judged.term;
  verdict.tolerance = judged.tolerance;
  const TermCheck* worst = nullptr;
  const SetupJudgement* worst_setup = nullptr;
  bool shown = false;  // the submission's term shows light in some setup where it should
  // A term wrong by one factor in every setup where it is wrong (a changed strength or constant).
  float low = std::numeric_limits<float>::infinity(), high = 0;
  bool scaled = true;
  for (const SetupJudgement& setup : setups) {
    for (const TermCheck& check : setup.terms) {
      if (check.term != judged.term || check.status == Status::untested) continue;
      ++verdict.setups_judged;
      verdict.setups.push_back(figures_in(check, setup.name, wrong_alone));
      if (explained_elsewhere(check, wrong_alone)) continue;
      if (check.comparison.support > 0 && (check.status == Status::ok || check.how != TermFault::missing))
        shown = true;
      verdict.fail_fraction = std::max(verdict.fail_fraction, check.comparison.fail_fraction());
      if (check.status != Status::wrong) continue;
      ++verdict.setups_wrong;
      verdict.non_finite += check.comparison.non_finite;
      // A setup wrong by its bias alone (each pixel within tolerance) does not gainsay a factor.
      scaled = scaled && (check.scale.has_value() || check.bias.has_value());
      if (check.scale) low = std::min(low, *check.scale), high = std::max(high, *check.scale);
      if (worst == nullptr || shows_better(check, setup, *worst, *worst_setup, hard_scenes)) {
        worst = &check;
        worst_setup = &setup;
      }
    }
  }
  if (verdict.setups_judged == 0)
    verdict.status = Status::untested;
  else
    verdict.status = verdict.setups_wrong ? Status::wrong : Status::ok;
  if (worst != nullptr) take_worst(verdict, *worst, *worst_setup);
  if (!scaled || high > low * 1.05f) verdict.scale.reset();
  // Dark in the worst setup but lit where it should be elsewhere: not missing, only wrong.
  if (verdict.how == TermFault::missing && shown) verdict.how = TermFault::wrong;
  return verdict;
}

std::optional<Finding> blame_uncontrolled_light(const spec::Task& task,
                                                const std::vector<SetupJudgement>& setups,
                                                std::vector<TermVerdict>& verdicts) {
  const auto setup = std::find_if(setups.begin(), setups.end(),
                                  [](const SetupJudgement& s) { return s.uncontrolled_light; });
  if (setup == setups.end()) return std::nullopt;
  // The term's status says so too, so the report never blames a term it calls ok.
  const std::optional<Term> blamed = uncontrolled_light_term(task, verdicts);
  for (TermVerdict& v : verdicts)
    if (blamed && v.term == *blamed && v.status == Status::ok) v.status = Status::wrong;
  Finding f;
  f.severity = Severity::error;
  f.term = blamed;
  f.code = Rule::light_uncontrolled;
  f.message = task.interface.shared_light_colour()
                  ? "Your shader adds light that no uniform controls: with every material coefficient set to "
                    "zero, the object is still lit."
                  : "Your shader adds light that no uniform controls: with every material coefficient and "
                    "light intensity set to zero, the object is still lit.";
  f.hint = "Build every term from the uniforms (ambient is " + term_product(task, Term::ambient) +
           ") instead of fixed numbers.";
  f.scene = setup->name;
  if (setup->dark.worst) {
    f.pixel = std::array<int, 2>{setup->dark.worst->x, setup->dark.worst->y};
    f.expected = setup->dark.worst->expected;
    f.actual = setup->dark.worst->actual;
  }
  return f;
}

void add_setup_findings(const std::vector<SetupJudgement>& setups, std::vector<Finding>& findings) {
  bool combined_reported = false;
  for (const SetupJudgement& setup : setups)
    for (const Finding& f : setup.findings) {
      if (f.code == FindingCode{Rule::combined_wrong}) {
        if (combined_reported) continue;
        combined_reported = true;
      }
      findings.push_back(f);
    }
}

}  // namespace grader::judge
