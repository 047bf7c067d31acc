// The shared NaN's blame (docs/judging.md section 4): the evidence, the rules, and
// blame_shared_nan, which applies them in order.
#include "judge/nan_blame.h"

#include <algorithm>
#include <cmath>

#include "judge/rules.h"

namespace grader::judge {
namespace {

using spec::Term;

// Whether a render holds Inf at a pixel, in some channel, and NaN in none.
bool holds_infinity(const Image& image, std::size_t pixel) {
  const float* p = &image.rgba[pixel * 4];
  const bool any_nan = std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2]);
  return !any_nan && (std::isinf(p[0]) || std::isinf(p[1]) || std::isinf(p[2]));
}

bool names_any(const std::vector<bool>& blamed) {
  return std::find(blamed.begin(), blamed.end(), true) != blamed.end();
}

// Adds one shared pixel to the evidence. `isolated` holds each term's own pass (or null),
// `floors` each term's absolute tolerance.
void count_pixel(NanEvidence& evidence, const std::vector<const PassRender*>& isolated,
                 const std::vector<float>& floors, std::size_t pixel) {
  ++evidence.shared;
  bool overflow = false;
  for (std::size_t t = 0; t < isolated.size(); ++t) {
    if (isolated[t] == nullptr || !holds_infinity(isolated[t]->submission, pixel)) continue;
    ++evidence.infinite[t];
    overflow = true;
  }
  if (overflow) {
    ++evidence.overflow;
    return;
  }
  ++evidence.nan;
  std::size_t zero_here = 0, which = 0;
  for (std::size_t t = 0; t < isolated.size(); ++t) {
    if (isolated[t] == nullptr) continue;
    const Image& reference = isolated[t]->reference;
    if (reference.covered[pixel] && magnitude(reference, pixel) > floors[t]) continue;
    ++evidence.zero[t];
    ++zero_here;
    which = t;
  }
  if (zero_here == 1) ++evidence.alone[which];
  if (zero_here >= 2) ++evidence.ambiguous;
}

}  // namespace

std::vector<std::uint8_t> shared_nan_mask(const spec::Task& task, const SetupRenders& renders) {
  // Straight from the renders, pixel by pixel: no mask per term (three allocations and three
  // walks of a setup for every submission, where almost always no pixel is NaN); and only the
  // renders that hold any NaN or Inf, found by one branchless walk each.
  std::vector<const Image*> images;
  for (Term term : plan::lighting_terms(task))
    if (const PassRender* render = renders.find(spec::term_name(term))) images.push_back(&render->submission);
  std::vector<std::uint8_t> shared(images.empty() ? 0 : images.front()->pixel_count(), 0);
  std::erase_if(images, [&](const Image* image) {
    return image->pixel_count() != shared.size() || !image->any_non_finite_covered();
  });
  if (images.size() < 2) return shared;
  for (std::size_t i = 0; i < shared.size(); ++i) {
    int with_nan = 0;
    for (const Image* image : images) with_nan += image->covered[i] && !image->finite_at(i) ? 1 : 0;
    shared[i] = with_nan >= 2 ? 1 : 0;
  }
  return shared;
}

NanEvidence count_shared_nan(const spec::Task& task, const std::vector<SetupRenders>& setups,
                             const std::vector<std::vector<std::uint8_t>>* masks) {
  const std::vector<Term> terms = plan::lighting_terms(task);
  std::vector<float> floors;
  for (Term term : terms) floors.push_back(tolerance_of(task, term).absolute);
  NanEvidence evidence(terms.size());
  std::vector<std::vector<std::uint8_t>> made;
  if (masks == nullptr) {
    for (const SetupRenders& renders : setups) made.push_back(shared_nan_mask(task, renders));
    masks = &made;
  }
  for (std::size_t s = 0; s < setups.size(); ++s) {
    const SetupRenders& renders = setups[s];
    const std::vector<std::uint8_t>& shared = (*masks)[s];
    std::vector<const PassRender*> isolated(terms.size(), nullptr);
    for (std::size_t t = 0; t < terms.size(); ++t) isolated[t] = renders.find(spec::term_name(terms[t]));
    for (std::size_t i = 0; i < shared.size(); ++i)
      if (shared[i]) count_pixel(evidence, isolated, floors, i);
  }
  return evidence;
}

std::vector<bool> blame_overflow(const NanEvidence& evidence) {
  // An overflow shows as Inf in the render of the term that made it, where its own coefficients
  // scale it, and as NaN (0 * Inf) in the renders of the others. Its own render may be NaN on
  // some of those pixels too, where a factor of its own is zero (a spot light's cone), so
  // those pixels are left to the rules after this one.
  std::vector<bool> blamed(evidence.terms(), false);
  for (std::size_t t = 0; t < blamed.size(); ++t)
    blamed[t] = evidence.infinite[t] > 0 && 20 * evidence.infinite[t] >= evidence.overflow;
  return blamed;
}

std::vector<bool> blame_zero_reference(const NanEvidence& evidence) {
  std::vector<bool> blamed(evidence.terms(), false);
  for (std::size_t t = 0; t < blamed.size(); ++t)
    blamed[t] = static_cast<double>(evidence.zero[t]) >= 0.95 * static_cast<double>(evidence.nan);
  return blamed;
}

std::vector<bool> blame_clear_majority(const NanEvidence& evidence) {
  const std::vector<std::size_t>& alone = evidence.alone;
  std::vector<bool> blamed(alone.size(), false);
  if (alone.empty()) return blamed;
  const std::size_t most = *std::max_element(alone.begin(), alone.end());
  const bool clear = 2 * most > evidence.nan - evidence.ambiguous &&
                     std::all_of(alone.begin(), alone.end(),
                                 [&](std::size_t count) { return count == most || 4 * count <= most; });
  if (!clear) return blamed;
  for (std::size_t t = 0; t < alone.size(); ++t) blamed[t] = alone[t] == most;
  return blamed;
}

std::vector<bool> blame_leftovers_on_overflow(const std::vector<bool>& overflow) { return overflow; }

std::vector<bool> blame_every_term(std::size_t terms) { return std::vector<bool>(terms, true); }

std::vector<bool> blame_shared_nan(const spec::Task& task, const std::vector<SetupRenders>& setups,
                                   const std::vector<std::vector<std::uint8_t>>* masks) {
  const NanEvidence evidence = count_shared_nan(task, setups, masks);
  if (evidence.shared == 0) return std::vector<bool>(evidence.terms(), false);
  // 1. Inf in a term's own render: that term overflowed.
  const std::vector<bool> overflow = blame_overflow(evidence);
  if (evidence.nan == 0) return overflow;
  // The NaN that no render holds as Inf goes to the first of these rules that names a term.
  std::vector<bool> blamed = blame_zero_reference(evidence);               // 2. zero on 95% of it
  if (!names_any(blamed)) blamed = blame_clear_majority(evidence);         // 3. zero alone, mostly
  if (!names_any(blamed)) blamed = blame_leftovers_on_overflow(overflow);  // 4. the overflow's
  if (!names_any(blamed)) blamed = blame_every_term(evidence.terms());     // 5. every term
  for (std::size_t t = 0; t < blamed.size(); ++t) blamed[t] = blamed[t] || overflow[t];
  return blamed;
}

}  // namespace grader::judge
