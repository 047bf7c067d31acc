// The judging rules (docs/judging.md section 8), one function each: judge_setup applies the
// per-setup rules in order and combine the rules over all setups (judge.h). Each rule is
// declared here with its contract so that it can be read and tested alone; the NaN blame's
// rules are in nan_blame.h.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/image.h"
#include "grader/finding.h"
#include "judge/compare.h"
#include "judge/judge.h"
#include "spec/task.h"

namespace grader::judge {

// What the rules share.

// A term's tolerance: its own (`[terms.<term>]`) when the task judges it, else the task's.
const spec::Tolerance& tolerance_of(const spec::Task& task, spec::Term term);
// The fewest failing pixels that make a small region wrong (fails): fewer is a speck no one sees.
inline constexpr std::size_t kMinFailingPixels = 6;
// Whether a comparison fails, the first that holds: any NaN or Inf; more than
// max_fail_fraction of the compared pixels beyond tolerance; more than max_fail_fraction of
// the pixels where the reference shows (its support, at least kMinFailingPixels of them)
// beyond tolerance; or a patch of kMinFailingPixels neighbouring pixels far beyond it
// (Comparison::largest_far_cluster). The last two make an error confined to a small region,
// such as a highlight, count however small a share of the object it is. Or the term is biased.
bool fails(const Comparison& comparison, const spec::Tolerance& tolerance);

// A bias over the term's support (docs/judging.md section 5): on at least kMinBiasPixels clean
// pixels, the submission's sum is off the reference's by kBiasShare or more, at least
// kBiasAgreeing of the differences have that sign, and the bias per pixel and channel is at least
// a tenth of the absolute tolerance. Each pixel may be within tolerance; an error of one sign over
// the whole of a term is what noise does not make. Measured: correct formulations stay below
// 0.13% where their differences agree (0.74% where they do not), a term scaled by 0.95 is 5% off
// with every difference of one sign.
inline constexpr std::size_t kMinBiasPixels = 100;
inline constexpr double kBiasShare = 0.025;
inline constexpr double kBiasAgreeing = 0.9;
bool biased(const Comparison& comparison, const spec::Tolerance& tolerance);
// The largest |channel| of a render at a pixel, as the term contributes it.
float magnitude(const Image& image, std::size_t pixel);

// Per setup (judge_setup), in this order.

// Step 1, geometry: where the object lands, from the coverage of the full render.
// \param task  the task: geometry's tolerance (edge_radius, max_fail_fraction)
// \param full  the setup's full pass
// \return      geometry's check: wrong ("misplaced") when the coverage that differs away from
//              the reference's silhouette exceeds max_fail_fraction of the pixels either
//              render covers, with the worst such pixel; ok otherwise
TermCheck judge_geometry(const spec::Task& task, const PassRender& full);

// Step 2, the dark pass: every coefficient and light intensity zero.
struct DarkPassVerdict {
  Comparison comparison;
  bool uncontrolled_light = false;
};
// \param task    the task: its [tolerance] (no sensitivity: the reference is black)
// \param dark    the setup's dark pass
// \param shared  the shared NaN (shared_nan_mask), left out: it is blamed on terms, not light
// \return        the comparison, and whether the shader adds light that no uniform controls:
//                more than max_fail_fraction of the pixels beyond tolerance, NaN aside
DarkPassVerdict judge_dark_pass(const spec::Task& task, const PassRender& dark,
                                const std::vector<std::uint8_t>& shared);

// Step 3, each term alone: the term's own render against its tolerance, on its float values
// capped at 1 but not clamped at 0 (a negative term is wrong although it displays black).
// \param task    the task: the term's tolerance, with the sensitivity
// \param term    a lighting term
// \param render  the term's isolated pass
// \param base    the dark pass when its light is subtracted first (uncontrolled light), or null
// \param ignore  pixels left out: the shared NaN not blamed on this term, or null
// \return        ok, or wrong with `how` from classify_wrong_term; the comparison that decided
TermCheck judge_term(const spec::Task& task, spec::Term term, const PassRender& render,
                     const PassRender* base, const std::vector<std::uint8_t>* ignore);

// Step 3, for a term that is wrong: whether it is wrong only by a factor. The factor is the least
// squares fit of the submission's render to the reference's (over the pixels both cover, finite,
// not ignored); it is returned when the reference times it matches the submission within the
// term's tolerance and it is at least 2% away from 1.
std::optional<float> term_scale(const spec::Task& task, spec::Term term, const PassRender& render,
                                const std::vector<std::uint8_t>* ignore);
// The sums of a least-squares fit of `submission` by a multiple of `reference`, over the pixels
// both cover with finite values and `ignore` leaves in (term_scale; a free exponent's fit).
struct LeastSquares {
  double rr = 0, rs = 0, ss = 0;  // reference . reference, reference . submission, submission . submission
  double factor() const { return rr > 0 ? rs / rr : 0.0; }
  double residual(double k) const { return ss - 2 * k * rs + k * k * rr; }  // with the factor k
};
LeastSquares least_squares(const Image& reference, const Image& submission,
                           const std::vector<std::uint8_t>* ignore = nullptr);
// Whether `reference` times `factor` matches `submission` within the term's tolerance (with the
// reference's `sensitivity`, leaving out `ignore`).
bool matches_scaled(const spec::Task& task, spec::Term term, const Image& reference, float factor,
                    const Image& submission, const std::vector<float>& sensitivity,
                    const std::vector<std::uint8_t>* ignore = nullptr);
// Step 3, with a term that no uniform switches off (spec::unswitched_term): its render holds
// it alone, and every other term's render is judged less it (docs/judging.md section 13). A
// shader that holds another term's strength in its shader (`0.1 * uLightColor` for ambient)
// keeps that term on in the unswitched term's render, which then looks wrong while the other
// term looks missing. When the unswitched term's render, less a non-negative multiple of the
// references of other terms that are wrong in their own renders (least squares, with the term's own reference in the fit, whose part must
// stay within 5% of the excess's energy: an excess that is the term itself brighter is its own
// error), is within its
// tolerance, the unswitched term is right and
// each term with a multiple above 5% is wrong, "not_switched", naming the unswitched term as its
// partner.
// \param renders  the setup's renders
// \param ignore   the shared NaN not blamed on the unswitched term, or null
// \param checks   the setup's term checks, updated
// \return         whether a term was found on in the unswitched term's render
bool blame_unswitched_leaks(const spec::Task& task, const SetupRenders& renders,
                            const std::vector<std::uint8_t>* ignore, std::vector<TermCheck>& checks);
// Why a term's render is wrong, for the feedback, the first that holds: nan (NaN or Inf),
// negative (a channel below -floor), missing (no light in the render while the reference has
// some), unexpected (light while the reference has none), else wrong.
// \param comparison  the term's failing comparison
// \param floor       the term's absolute tolerance: light is a channel beyond it
TermFault classify_wrong_term(const Comparison& comparison, const Image& reference, const Image& submission,
                              float floor);

// Step 4, the full picture: a sum of terms as a viewer sees it, clamped to [0, 1].
// \param task    the task: its [tolerance], with the summed sensitivity of the terms on
// \param render  the full pass, or a pair pass (blame_hidden_terms_with_pairs)
// \param base    the dark pass when its light is subtracted first, or null
// \return        the comparison (wrong when fails(comparison, task.tolerance))
Comparison judge_full_picture(const spec::Task& task, const PassRender& render, const PassRender* base);

// Step 4, the pair rule, when the full picture is wrong while every term alone is right: each
// pair of lighting terms is compared; for a pair that is wrong, the term whose reference is zero
// where the pair fails (hides_negative) is wrong, "hidden_negative"; when neither is, both are
// wrong, "wrong_together" (one uses the other's uniforms). Each names the other as its partner;
// a term already wrong keeps its check.
// \param renders  the setup's renders, pairs included where rendered
// \param base     the dark pass when its light is subtracted first, or null
// \param checks   the setup's term checks, updated
// \param wanted   pairs not rendered yet are appended: render them and judge again
// \return         whether some pair is wrong (when none is and none is wanted: combined.wrong)
bool blame_hidden_terms_with_pairs(const spec::Task& task, const SetupRenders& renders,
                                   const PassRender* base, std::vector<TermCheck>& checks,
                                   std::vector<plan::Pass>& wanted);

// Whether a term hides a negative part in a pair: its reference is zero on at least half of the
// pixels where the pair fails, and its partner's is not.
// \param failing  per pixel, 1 where the pair fails
// \param floor    the task's absolute tolerance: a reference at most this is zero
bool hides_negative(const Image& reference, const Image& partner_reference,
                    const std::vector<std::uint8_t>& failing, float floor);

// Every term right alone, the sum wrong, and no pair of terms to blame.
Finding combined_wrong(const spec::SetupName& setup);

// Over all setups (combine), in this order.

// The terms wrong by their own renders in some setup (not only together with another term).
std::set<spec::Term> terms_wrong_alone(const std::vector<SetupJudgement>& setups);

// The 'explained elsewhere' rule: two terms wrong only together, where one of them is wrong
// alone in another setup, are explained by that one.
// \param check       one term's check in one setup
// \param wrong_alone from terms_wrong_alone
// \return            whether the check is cleared: it is wrong_together with a partner that is
//                    wrong alone somewhere, and its own term is not
bool explained_elsewhere(const TermCheck& check, const std::set<spec::Term>& wrong_alone);

// The worst setup per term: the term is wrong when it is wrong in any setup (checks explained
// elsewhere aside); the verdict features the setup where a person sees it best: an ordinary
// scene before a hard case, then the most visible error (Comparison::visible_error: its
// strength on the displayed picture over its pixels, not a share of the frame), then the
// largest share of failing pixels (the first of equals), with its worst pixel, or its first
// NaN. Its `how` is that setup's, except that a term dark there (missing) but lit where it
// should be in another setup is only wrong. Its `scale` is that setup's when every setup where
// it is wrong has one and they agree within 5% (one strength, changed everywhere alike).
// \param judged       the judged term, with its tolerance
// \param setups       every setup's judgement
// \param wrong_alone  from terms_wrong_alone
// \param hard_scenes  the names of the task's hard-case scenes (spec::Scene::hard)
// \return             untested when no setup judged the term, else wrong or ok
TermVerdict judge_term_over_setups(const spec::JudgedTerm& judged, const std::vector<SetupJudgement>& setups,
                                   const std::set<spec::Term>& wrong_alone,
                                   const std::set<std::string>& hard_scenes = {});

// The uncontrolled-light finding: light that no uniform controls is blamed on emission when the
// task judges it, else ambient, else the first lighting term judged, which becomes wrong.
// \param setups    every setup's judgement; the first with uncontrolled light is reported
// \param verdicts  the term verdicts; the blamed term's is set wrong when it was ok
// \return          the light.uncontrolled finding, or none when no setup has such light
std::optional<Finding> blame_uncontrolled_light(const spec::Task& task,
                                                const std::vector<SetupJudgement>& setups,
                                                std::vector<TermVerdict>& verdicts);

// The setups' own findings, in order, with the one combined.wrong finding: only the first
// setup's is kept, however many show it.
// \param findings  appended to
void add_setup_findings(const std::vector<SetupJudgement>& setups, std::vector<Finding>& findings);

}  // namespace grader::judge
