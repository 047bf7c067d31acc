// Image comparison against a per-pixel tolerance image. Pure functions over float images;
// nothing here touches GL.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/image.h"
#include "spec/task.h"

namespace grader::judge {

// How the values are read before comparing.
enum class ValueMode {
  display,       // clamped to [0, 1]: what a viewer sees (full and pair renders)
  contribution,  // capped at 1 but kept below 0: a term's own render, where a negative
                 // contribution is wrong even though it displays as black
};

struct PixelReport {
  int x = 0, y = 0;
  std::array<float, 3> expected{};
  std::array<float, 3> actual{};
  float difference = 0;  // largest channel difference to the best-matching neighbour
  float tolerance = 0;
};

struct Comparison {
  std::size_t compared = 0;    // pixels both renders cover
  std::size_t failed = 0;      // beyond tolerance, non-finite ones included
  std::size_t non_finite = 0;  // NaN or Inf in the submission
  float worst_excess = 0;      // largest (difference - tolerance) of a failing pixel
  std::optional<PixelReport> worst;
  std::optional<PixelReport> first_non_finite;
  // `failing` and `excess` are empty when no pixel failed (most comparisons of a class): read
  // them through their size.
  std::vector<std::uint8_t> failing;  // per pixel, 1 where it failed
  // Per pixel, for the difference heat maps: 0 where it matched or was not compared; where it
  // failed, how many times the tolerance the difference is, positive where the submission is
  // brighter than the reference and negative where it is darker; NaN where it is not finite.
  std::vector<float> excess;
  // Where the term lives (CompareInputs::visible_floor): the compared pixels where the reference
  // shows, and how many of them failed.
  std::size_t support = 0;
  std::size_t failed_in_support = 0;
  // The largest group of neighbouring pixels (8-connected) that are all far beyond tolerance
  // (kFarBeyond times it, or not finite): an error a person sees as a patch, however small a
  // share of the object it is.
  std::size_t largest_far_cluster = 0;
  // How plainly a person sees the failing pixels: the sum over them of the largest channel
  // difference as a display shows it (both values clamped to [0, 1]; a non-finite pixel counts
  // 1). Large for a strong error on many pixels, small for a faint one, however many.
  double visible_error = 0;
  // How far off the failing pixels are for their size: the sum over the finite ones of
  // |submission - reference| / max(|reference|, floor) on the largest channel, the floor the
  // term's absolute tolerance (CompareInputs::visible_floor, never below what a display shows).
  // Partial credit divides it by their number (report/score.h).
  double relative_error = 0;
  // With a visible_floor: whether the submission shows light anywhere it was compared (a
  // channel's magnitude above the floor). A term dark in every setup is absent, however many
  // setups it is right in for having nothing to show there (report/score.h).
  bool submission_shows = false;

  // A bias over the term's support (docs/judging.md section 5), from its clean pixels: shown,
  // inside the object (every neighbour covered in both renders), finite, and where the reference
  // is not sensitive (its tolerance at most twice the floor). `bias` is the sum of the
  // submission's differences over the sum of the reference's magnitudes there, channels added;
  // `bias_agreeing` the share of the differences' magnitude that has the bias's sign (1 for an
  // error of one sign); `bias_mean` the bias per pixel and channel, |sum of differences| / (3 n).
  std::size_t bias_pixels = 0;
  double bias = 0;
  double bias_agreeing = 0;
  double bias_mean = 0;

  // Stopped early (CompareInputs::give_up_above): `compared` counts every pixel it would have
  // compared, `failed` those failed so far (already too many); nothing else is complete.
  bool gave_up = false;

  double fail_fraction() const {
    return compared ? static_cast<double>(failed) / static_cast<double>(compared) : 0.0;
  }
};

// The tolerance image of a reference render: per pixel, how far a channel may be off. It is
// the absolute tolerance (never below what an 8-bit display can show) plus, where measured,
// `tolerance.sensitivity` times the reference's own change under small perturbations of its
// inputs: tight where the lighting is stable, open at steep highlights, the terminator and a
// spot cone's edge.
std::vector<float> tolerance_image(const Image& reference, const spec::Tolerance& tolerance,
                                   const std::vector<float>& sensitivity = {});
// The tolerance image's value without a sensitivity, the same at every pixel
// (CompareInputs::uniform_tolerance).
inline float uniform_tolerance(const spec::Tolerance& tolerance) {
  return std::max(tolerance.absolute, spec::kQuantizationFloor);
}

// Per pixel, the largest channel difference between `reference` and any of `perturbed`
// (pixels that only one covers count as unchanged: coverage has its own allowance).
std::vector<float> sensitivity_image(const Image& reference, const std::vector<Image>& perturbed);

// The reference as compare() reads it: per pixel its value (in the comparison's value mode,
// less the base when there is one) and whether it can match at all (covered and finite). It
// depends on the reference alone, so a session that compares many submissions with the same
// reference makes it once (PassRender::view).
struct ReferenceView {
  std::vector<std::array<float, 4>> value;  // red, green, blue and 0: one vector load a pixel
  std::vector<std::uint8_t> matchable;
  // 1 where the reference covers the pixel and its 8 neighbours (none off the image): half of
  // "inside the object" for the bias sums; compare() checks the submission's half.
  std::vector<std::uint8_t> interior;
};
// `interior`: make ReferenceView::interior too (a comparison without a visible floor, which sums
// no bias, has no use for it).
ReferenceView prepare_reference(const Image& reference, const Image* base, ValueMode mode, bool interior = true);

struct CompareInputs {
  const Image* reference = nullptr;
  const Image* submission = nullptr;
  // Per pixel, how far a channel may be off (tolerance_image); nullptr: `uniform_tolerance`
  // everywhere (the tolerance image of a render without its sensitivity, made for nothing).
  const std::vector<float>* tolerance = nullptr;
  int radius = 1;  // a pixel may match any reference pixel this near
  ValueMode mode = ValueMode::display;
  // Optional renders subtracted first (the dark pass: light that no uniform controls).
  const Image* reference_base = nullptr;
  const Image* submission_base = nullptr;
  const std::vector<std::uint8_t>* ignore = nullptr;  // pixels left out (blamed elsewhere)
  // When comparing with a mistake's render: NaN where the mistake has NaN too is a match.
  bool nan_matches_nan = false;
  // prepare_reference(*reference, reference_base, mode), when the caller keeps one; else made here.
  const ReferenceView* view = nullptr;
  // When not negative: a reference pixel "shows" where a channel's magnitude is above it (the
  // term's absolute tolerance), and Comparison::support counts those pixels.
  float visible_floor = -1.0f;
  float uniform_tolerance = 0.0f;  // read when `tolerance` is nullptr
  // When not negative: stop as soon as more than this share of the pixels compared has failed,
  // for a caller that needs only to know that (Comparison::gave_up).
  double give_up_above = -1.0;
};

// How many times its tolerance a pixel's difference must be for it to count in a far cluster.
inline constexpr float kFarBeyond = 2.0f;

Comparison compare(const CompareInputs& inputs);

struct CoverageComparison {
  std::size_t union_covered = 0;
  std::size_t mismatched = 0;  // covered in one only, and not within radius of an edge
  std::optional<std::array<int, 2>> worst_pixel;
  bool reference_covered_here = false;  // at worst_pixel
  double mismatch_fraction() const {
    return union_covered ? static_cast<double>(mismatched) / static_cast<double>(union_covered) : 0.0;
  }
};

// Where the object lands: coverage differences away from the reference's silhouette.
CoverageComparison compare_coverage(const Image& reference, const Image& submission, int radius);

}  // namespace grader::judge
