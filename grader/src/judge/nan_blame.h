// The NaN blame's parts (docs/judging.md section 4): the evidence that the shared NaN and Inf
// leave, counted once over every setup, and each rule that reads it. blame_shared_nan
// (judge.h) applies them in order; they are declared here so that each can be tested alone.
#pragma once

#include <cstddef>
#include <vector>

#include "judge/judge.h"
#include "spec/task.h"

namespace grader::judge {

// What the shared pixels (shared_nan_mask) of every setup say, summed over the setups. The
// per-term counts are indexed like plan::lighting_terms(task).
struct NanEvidence {
  explicit NanEvidence(std::size_t terms = 0) : infinite(terms, 0), zero(terms, 0), alone(terms, 0) {}

  std::size_t shared = 0;             // shared pixels
  std::size_t overflow = 0;           // of them, those where some term's own render holds Inf (and no NaN)
  std::size_t nan = 0;                // the others: NaN that no render holds as Inf
  std::size_t ambiguous = 0;          // of `nan`, those where two or more terms' references are zero
  std::vector<std::size_t> infinite;  // per term: `overflow` pixels where its render holds Inf
  std::vector<std::size_t> zero;      // per term: `nan` pixels where its reference is (near) zero
  std::vector<std::size_t> alone;     // per term: `nan` pixels where its reference alone is zero

  std::size_t terms() const { return zero.size(); }
};

// Counts the evidence of the NaN and Inf shared between terms.
// \param task    the task: its lighting terms, and each term's absolute tolerance, below which
//                a reference counts as zero (not covered counts as zero too)
// \param setups  every setup's renders; each must hold the isolated pass of every lighting
//                term for its pixels to count (a missing pass counts as neither Inf nor zero)
// \param masks   shared_nan_mask of each setup, one per setup, when the caller made them;
//                nullptr: made here
// \return        the counts, summed over the setups
NanEvidence count_shared_nan(const spec::Task& task, const std::vector<SetupRenders>& setups,
                             const std::vector<std::vector<std::uint8_t>>* masks = nullptr);

// Rule 1, overflow: a term whose own render holds Inf (0 * Inf is NaN in the others).
// \param evidence  from count_shared_nan
// \return          per term, blamed when it holds Inf on at least 5% of the overflow pixels
std::vector<bool> blame_overflow(const NanEvidence& evidence);

// Rule 2, zero reference: the NaN that no render holds as Inf is where a term should be dark
// (a pow of a negative base where the highlight is zero).
// \param evidence  from count_shared_nan, with evidence.nan > 0
// \return          per term, blamed when its reference is zero on at least 95% of that NaN;
//                  no term when none is
std::vector<bool> blame_zero_reference(const NanEvidence& evidence);

// Rule 3, clear majority: a per-vertex NaN, interpolated over whole triangles, reaches pixels
// where the term that made it is lit, but far fewer than for any other term. Only pixels where
// one term's reference alone is zero are counted: where two are zero nothing tells them apart.
// \param evidence  from count_shared_nan, with evidence.nan > 0
// \return          the term whose reference alone is zero on the most pixels (all that tie),
//                  when that is over half of the unambiguous NaN and at least four times every
//                  other term's count; else no term
std::vector<bool> blame_clear_majority(const NanEvidence& evidence);

// Rule 4, overflow's leftovers: NaN that rules 2 and 3 leave is the overflow's too, beside one
// (it crossed a zero factor of the term that made it, a spot light's cone, say).
// \param overflow  rule 1's blame
// \return          that blame: no term when there was no overflow
std::vector<bool> blame_leftovers_on_overflow(const std::vector<bool>& overflow);

// Rule 5, blame all: nothing tells the terms apart.
// \param terms  how many lighting terms
// \return       every term
std::vector<bool> blame_every_term(std::size_t terms);

}  // namespace grader::judge
