// Tests for judge/compare: per-pixel tolerance, position deviation, non-finite values, value
// modes, ignore masks, base subtraction and coverage.
#include "judge/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/image.h"
#include "spec/task.h"

namespace grader::judge {
namespace {

constexpr int kSize = 8;

// An image whose every pixel is covered and has the colour (v, v, v).
Image flat(float v, int w = kSize, int h = kSize) {
  Image image(w, h);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    image.covered[i] = 1;
    for (std::size_t c = 0; c < 3; ++c) image.rgba[i * 4 + c] = v;
    image.rgba[i * 4 + 3] = 1.0f;
  }
  return image;
}

void set(Image& image, int x, int y, float v) {
  for (std::size_t c = 0; c < 3; ++c) image.rgba[image.index(x, y) * 4 + c] = v;
}

void set_channel(Image& image, int x, int y, std::size_t c, float v) {
  image.rgba[image.index(x, y) * 4 + c] = v;
}

// Black for x < edge, white from `edge` on.
Image step(int edge) {
  Image image = flat(0.0f);
  for (int y = 0; y < kSize; ++y)
    for (int x = edge; x < kSize; ++x) set(image, x, y, 1.0f);
  return image;
}

spec::Tolerance tolerance(float absolute) {
  spec::Tolerance t;
  t.absolute = absolute;
  return t;
}

// 1/16 is exact in binary, so the boundary probes below are exact.
constexpr float kTol = 0.0625f;

struct Renders {
  Image reference;
  Image submission;
  std::vector<float> tolerance_pixels;
  CompareInputs inputs(int radius = 1, ValueMode mode = ValueMode::display) const {
    CompareInputs in;
    in.reference = &reference;
    in.submission = &submission;
    in.tolerance = &tolerance_pixels;
    in.radius = radius;
    in.mode = mode;
    return in;
  }
};

Renders make(Image reference, Image submission, float absolute = kTol) {
  Renders s{std::move(reference), std::move(submission), {}};
  s.tolerance_pixels = tolerance_image(s.reference, tolerance(absolute));
  return s;
}

TEST(CompareTolerance, ImageHoldsTheAbsoluteTolerancePerPixel) {
  const Image reference = flat(0.5f, 5, 3);
  const std::vector<float> t = tolerance_image(reference, tolerance(0.02f));
  ASSERT_EQ(t.size(), 15u);
  for (float v : t) EXPECT_FLOAT_EQ(v, 0.02f);
}

TEST(CompareImages, IdenticalImagesHaveNoFailures) {
  const Renders s = make(step(4), step(4));
  const Comparison c = compare(s.inputs(0));
  EXPECT_EQ(c.compared, static_cast<std::size_t>(kSize * kSize));
  EXPECT_EQ(c.failed, 0u);
  EXPECT_EQ(c.non_finite, 0u);
  EXPECT_DOUBLE_EQ(c.fail_fraction(), 0.0);
  EXPECT_FALSE(c.worst.has_value());
  // Nothing failed: no per-pixel maps are made (Comparison::failing).
  EXPECT_TRUE(c.failing.empty());
  EXPECT_TRUE(c.excess.empty());
}

TEST(CompareImages, JustBelowTolerancePasses) {
  Renders s = make(flat(0.5f), flat(0.5f));
  set_channel(s.submission, 3, 3, 1, 0.5f + kTol * 0.99f);
  set_channel(s.submission, 4, 4, 2, 0.5f - kTol * 0.99f);
  EXPECT_EQ(compare(s.inputs(0)).failed, 0u);
  EXPECT_EQ(compare(s.inputs(1)).failed, 0u);
}

TEST(CompareImages, ExactlyAtTolerancePasses) {
  Renders s = make(flat(0.5f), flat(0.5f));
  set_channel(s.submission, 3, 3, 0, 0.5f + kTol);
  EXPECT_EQ(compare(s.inputs(0)).failed, 0u);
}

TEST(CompareImages, JustAboveToleranceFails) {
  Renders s = make(flat(0.5f), flat(0.5f));
  set_channel(s.submission, 3, 2, 1, 0.5f + kTol * 1.01f);
  const Comparison c = compare(s.inputs(0));
  EXPECT_EQ(c.compared, static_cast<std::size_t>(kSize * kSize));
  EXPECT_EQ(c.failed, 1u);
  EXPECT_EQ(c.non_finite, 0u);
  EXPECT_EQ(c.failing[s.reference.index(3, 2)], 1);
  EXPECT_DOUBLE_EQ(c.fail_fraction(), 1.0 / (kSize * kSize));
  ASSERT_TRUE(c.worst.has_value());
  EXPECT_EQ(c.worst->x, 3);
  EXPECT_EQ(c.worst->y, 2);
  EXPECT_FLOAT_EQ(c.worst->expected[1], 0.5f);
  EXPECT_FLOAT_EQ(c.worst->actual[1], 0.5f + kTol * 1.01f);
  EXPECT_NEAR(c.worst->difference, kTol * 1.01f, 1e-6f);
  EXPECT_FLOAT_EQ(c.worst->tolerance, kTol);
  EXPECT_NEAR(c.worst_excess, kTol * 0.01f, 1e-6f);
}

// Where the term lives: the support counts the pixels where the reference shows, and the far
// cluster the largest patch of neighbouring pixels at least kFarBeyond times the tolerance off.
TEST(CompareRegions, TheSupportAndTheLargestFarPatchAreCounted) {
  Image reference = flat(0.0f);
  for (int y = 1; y <= 3; ++y)
    for (int x = 1; x <= 3; ++x) set(reference, x, y, 0.8f);  // a 3x3 highlight
  Renders s = make(reference, reference);
  for (int y = 1; y <= 3; ++y)
    for (int x = 1; x <= 2; ++x) set(s.submission, x, y, 0.8f - 3 * kTol);  // six pixels far off
  set(s.submission, 6, 6, 4 * kTol);  // a speck apart, where the reference is black
  CompareInputs in = s.inputs(0);
  in.visible_floor = kTol;
  const Comparison c = compare(in);
  EXPECT_EQ(c.support, 9u);
  EXPECT_EQ(c.failed_in_support, 6u);
  EXPECT_EQ(c.failed, 7u);
  EXPECT_EQ(c.largest_far_cluster, 6u);
  // Just beyond the tolerance is not far: no patch.
  for (int y = 1; y <= 3; ++y)
    for (int x = 1; x <= 2; ++x) set(s.submission, x, y, 0.8f - 1.5f * kTol);
  EXPECT_EQ(compare(in).largest_far_cluster, 1u);  // the speck alone
  // Without a floor there is no support.
  EXPECT_EQ(compare(s.inputs(0)).support, 0u);
}

// The bias over the support: the differences summed over the reference's magnitudes, on the
// clean pixels (inside the object, not sensitive), and how much of them has that sign.
TEST(CompareBias, AnErrorOfOneSignOverTheWholeTermIsMeasured) {
  constexpr int kWide = 16;
  Image reference = flat(0.4f, kWide, kWide);
  Image darker = flat(0.4f * 0.95f, kWide, kWide);  // 0.02 off: within a tolerance of 0.0625
  Renders s = make(reference, darker);
  CompareInputs in = s.inputs(0, ValueMode::contribution);
  in.visible_floor = kTol;
  const Comparison c = compare(in);
  EXPECT_EQ(c.failed, 0u);
  EXPECT_EQ(c.bias_pixels, 14u * 14u);  // the border has neighbours outside the image
  EXPECT_NEAR(c.bias, -0.05, 1e-6);
  EXPECT_DOUBLE_EQ(c.bias_agreeing, 1.0);
  EXPECT_NEAR(c.bias_mean, 0.02, 1e-6);
  // Noise of both signs sums to nothing and agrees on half.
  Image noisy = reference;
  for (int y = 0; y < kWide; ++y)
    for (int x = 0; x < kWide; ++x) set(noisy, x, y, (x + y) % 2 ? 0.42f : 0.38f);
  Renders n = make(reference, noisy);
  CompareInputs noise = n.inputs(0, ValueMode::contribution);
  noise.visible_floor = kTol;
  const Comparison nc = compare(noise);
  EXPECT_NEAR(nc.bias, 0.0, 1e-6);
  EXPECT_NEAR(nc.bias_agreeing, 0.5, 1e-6);
  // Where the reference is sensitive (its tolerance above twice the floor) nothing is counted.
  Renders sensitive = make(reference, darker);
  std::fill(sensitive.tolerance_pixels.begin(), sensitive.tolerance_pixels.end(), 3 * kTol);
  CompareInputs open = sensitive.inputs(0, ValueMode::contribution);
  open.visible_floor = kTol;
  EXPECT_EQ(compare(open).bias_pixels, 0u);
  // Without a floor there is no support and no bias.
  EXPECT_EQ(compare(s.inputs(0, ValueMode::contribution)).bias_pixels, 0u);
}

// For partial credit: the failing pixels' error for their size, summed (a dim pixel off by half
// of itself counts as a bright one off by half of itself; a black one against the floor), and
// whether the submission shows light at all.
TEST(CompareRegions, TheRelativeErrorOfTheFailingPixelsIsSummedAndLightIsNoticed) {
  Image reference = flat(0.0f);
  for (int y = 1; y <= 3; ++y)
    for (int x = 1; x <= 3; ++x) set(reference, x, y, 0.8f);
  set(reference, 5, 5, 0.2f);
  Renders s = make(reference, reference);
  set(s.submission, 1, 1, 0.4f);      // half of 0.8 too dark: 0.5
  set(s.submission, 5, 5, 0.1f);      // half of 0.2 too dark: 0.5
  set(s.submission, 7, 7, 2 * kTol);  // where the reference is black: 2 floors
  set_channel(s.submission, 2, 2, 0, std::numeric_limits<float>::quiet_NaN());  // not summed
  CompareInputs in = s.inputs(0, ValueMode::contribution);
  in.visible_floor = kTol;
  const Comparison c = compare(in);
  EXPECT_EQ(c.failed, 4u);
  EXPECT_EQ(c.non_finite, 1u);
  EXPECT_NEAR(c.relative_error, 0.5 + 0.5 + 2.0, 1e-5);
  EXPECT_TRUE(c.submission_shows);
  // A submission dark everywhere shows nothing; neither does one without a floor to show above.
  Renders dark = make(reference, flat(0.0f));
  CompareInputs dark_in = dark.inputs(0, ValueMode::contribution);
  dark_in.visible_floor = kTol;
  EXPECT_FALSE(compare(dark_in).submission_shows);
  EXPECT_NEAR(compare(dark_in).relative_error, 10.0, 1e-5);  // ten lit pixels, each wholly off
  EXPECT_FALSE(compare(s.inputs(0)).submission_shows);
}

TEST(CompareImages, JustBelowAndAboveInOneImage) {
  // Filament's imagediff style: probe both sides of the threshold in one run.
  Renders s = make(flat(0.25f), flat(0.25f));
  set(s.submission, 1, 1, 0.25f + kTol * 0.999f);
  set(s.submission, 6, 6, 0.25f + kTol * 1.001f);
  set(s.submission, 1, 6, 0.25f - kTol * 0.999f);
  set(s.submission, 6, 1, 0.25f - kTol * 1.001f);
  const Comparison c = compare(s.inputs(1));
  EXPECT_EQ(c.failed, 2u);
  EXPECT_EQ(c.failing[s.reference.index(6, 6)], 1);
  EXPECT_EQ(c.failing[s.reference.index(6, 1)], 1);
  EXPECT_EQ(c.failing[s.reference.index(1, 1)], 0);
  EXPECT_EQ(c.failing[s.reference.index(1, 6)], 0);
}

TEST(CompareImages, WorstIsTheLargestExcess) {
  Renders s = make(flat(0.5f), flat(0.5f));
  set(s.submission, 1, 1, 0.7f);
  set(s.submission, 5, 5, 0.9f);
  set(s.submission, 6, 2, 0.6f);
  const Comparison c = compare(s.inputs(0));
  EXPECT_EQ(c.failed, 3u);
  ASSERT_TRUE(c.worst.has_value());
  EXPECT_EQ(c.worst->x, 5);
  EXPECT_EQ(c.worst->y, 5);
  EXPECT_NEAR(c.worst_excess, 0.4f - kTol, 1e-6f);
}

TEST(CompareImages, OneChannelIsEnoughToFail) {
  Renders s = make(flat(0.5f), flat(0.5f));
  set_channel(s.submission, 2, 2, 2, 0.0f);
  EXPECT_EQ(compare(s.inputs(0)).failed, 1u);
}

TEST(ComparePositionDeviation, OnePixelEdgeShiftPassesWithRadiusOne) {
  const Renders s = make(step(4), step(5));
  EXPECT_EQ(compare(s.inputs(1)).failed, 0u);
}

TEST(ComparePositionDeviation, OnePixelEdgeShiftFailsWithRadiusZero) {
  const Renders s = make(step(4), step(5));
  const Comparison c = compare(s.inputs(0));
  EXPECT_EQ(c.failed, static_cast<std::size_t>(kSize));  // the column x = 4
  for (int y = 0; y < kSize; ++y) EXPECT_EQ(c.failing[s.reference.index(4, y)], 1) << y;
}

TEST(ComparePositionDeviation, TwoPixelShiftFailsWithRadiusOne) {
  const Renders s = make(step(3), step(5));
  const Comparison c = compare(s.inputs(1));
  EXPECT_EQ(c.failed, static_cast<std::size_t>(kSize));  // the column x = 3
  EXPECT_EQ(compare(s.inputs(2)).failed, 0u);
}

TEST(ComparePositionDeviation, ShiftInTheOtherDirectionAndVertically) {
  // Left shift of the edge, and a horizontal edge moved down a row.
  EXPECT_EQ(compare(make(step(4), step(3)).inputs(1)).failed, 0u);
  Image top = flat(0.0f), lower = flat(0.0f);
  for (int x = 0; x < kSize; ++x) {
    for (int y = 4; y < kSize; ++y) set(top, x, y, 1.0f);
    for (int y = 5; y < kSize; ++y) set(lower, x, y, 1.0f);
  }
  const Renders s = make(top, lower);
  EXPECT_EQ(compare(s.inputs(1)).failed, 0u);
  EXPECT_EQ(compare(s.inputs(0)).failed, static_cast<std::size_t>(kSize));
}

TEST(CompareNonFinite, NanAndInfFail) {
  Renders s = make(flat(0.5f), flat(0.5f));
  set_channel(s.submission, 2, 3, 0, std::numeric_limits<float>::quiet_NaN());
  set_channel(s.submission, 5, 5, 2, std::numeric_limits<float>::infinity());
  set_channel(s.submission, 6, 6, 1, -std::numeric_limits<float>::infinity());
  for (int radius : {0, 1}) {
    for (ValueMode mode : {ValueMode::display, ValueMode::contribution}) {
      const Comparison c = compare(s.inputs(radius, mode));
      EXPECT_EQ(c.failed, 3u);
      EXPECT_EQ(c.non_finite, 3u);
      EXPECT_EQ(c.failing[s.reference.index(2, 3)], 1);
      EXPECT_EQ(c.failing[s.reference.index(5, 5)], 1);
      EXPECT_EQ(c.failing[s.reference.index(6, 6)], 1);
      ASSERT_TRUE(c.first_non_finite.has_value());
      EXPECT_EQ(c.first_non_finite->x, 2);  // in reading order
      EXPECT_EQ(c.first_non_finite->y, 3);
      EXPECT_TRUE(std::isnan(c.first_non_finite->actual[0]));
      EXPECT_FLOAT_EQ(c.first_non_finite->expected[0], 0.5f);
    }
  }
}

TEST(CompareNonFinite, NanNeverHidesInsideTheNeighbourhood) {
  // A NaN next to a reference pixel of any value still fails: NaN compares false with all.
  Renders s = make(step(4), step(4));
  set(s.submission, 4, 4, std::numeric_limits<float>::quiet_NaN());
  const Comparison c = compare(s.inputs(2));
  EXPECT_EQ(c.failed, 1u);
  EXPECT_EQ(c.non_finite, 1u);
}

TEST(CompareNonFinite, AnImageSaysWhichCoveredPixelsAreNotFinite) {
  Image image = flat(0.5f);
  EXPECT_FALSE(image.any_non_finite_covered());
  // Finite however large.
  set_channel(image, 0, 1, 0, 3e38f);
  set_channel(image, 0, 1, 1, 3e38f);
  EXPECT_TRUE(image.finite_at(image.index(0, 1)));
  EXPECT_FALSE(image.any_non_finite_covered());
  set_channel(image, 3, 0, 1, std::numeric_limits<float>::quiet_NaN());
  image.covered[image.index(3, 0)] = 0;  // not drawn: not the student's fault (the quick walk's
  EXPECT_FALSE(image.any_non_finite_covered());  // doubt, settled pixel by pixel)
  set_channel(image, 1, 0, 2, std::numeric_limits<float>::quiet_NaN());
  set_channel(image, 2, 0, 0, -std::numeric_limits<float>::infinity());
  EXPECT_TRUE(image.any_non_finite_covered());
  EXPECT_TRUE(image.finite_at(image.index(0, 0)));
  EXPECT_FALSE(image.finite_at(image.index(1, 0)));
  EXPECT_FALSE(image.finite_at(image.index(2, 0)));
}

TEST(CompareValueMode, ContributionKeepsNegativeValues) {
  Renders s = make(flat(0.0f), flat(0.0f));
  set(s.submission, 2, 2, -0.3f);
  const Comparison c = compare(s.inputs(1, ValueMode::contribution));
  EXPECT_EQ(c.failed, 1u);
  ASSERT_TRUE(c.worst.has_value());
  EXPECT_FLOAT_EQ(c.worst->actual[0], -0.3f);
  EXPECT_FLOAT_EQ(c.worst->expected[0], 0.0f);
}

TEST(CompareValueMode, DisplayClampsNegativeValues) {
  Renders s = make(flat(0.0f), flat(0.0f));
  set(s.submission, 2, 2, -0.3f);
  EXPECT_EQ(compare(s.inputs(1, ValueMode::display)).failed, 0u);
}

TEST(CompareValueMode, ValuesAboveOneAreCappedInBothModes) {
  Renders s = make(flat(1.0f), flat(1.0f));
  set(s.submission, 4, 4, 1.5f);
  set(s.reference, 5, 5, 3.0f);  // a reference above one caps too
  for (ValueMode mode : {ValueMode::display, ValueMode::contribution})
    EXPECT_EQ(compare(s.inputs(0, mode)).failed, 0u);
}

TEST(CompareValueMode, CappingDoesNotHideTooDarkValues) {
  Renders s = make(flat(1.5f), flat(0.9f));
  for (ValueMode mode : {ValueMode::display, ValueMode::contribution})
    EXPECT_EQ(compare(s.inputs(0, mode)).failed, static_cast<std::size_t>(kSize * kSize));
}

TEST(CompareMasks, IgnoredPixelsAreLeftOut) {
  Renders s = make(flat(0.5f), flat(0.5f));
  set(s.submission, 1, 1, 0.0f);
  set(s.submission, 6, 6, std::numeric_limits<float>::quiet_NaN());
  std::vector<std::uint8_t> ignore(s.reference.pixel_count(), 0);
  ignore[s.reference.index(1, 1)] = 1;
  ignore[s.reference.index(6, 6)] = 1;
  CompareInputs in = s.inputs(0);
  EXPECT_EQ(compare(in).failed, 2u);
  in.ignore = &ignore;
  const Comparison c = compare(in);
  EXPECT_EQ(c.failed, 0u);
  EXPECT_EQ(c.non_finite, 0u);
  EXPECT_EQ(c.compared, static_cast<std::size_t>(kSize * kSize - 2));
}

TEST(CompareMasks, OnlyPixelsBothRendersCoverAreCompared) {
  Renders s = make(flat(0.5f), flat(0.9f));
  for (int x = 0; x < kSize; ++x) {
    s.reference.covered[s.reference.index(x, 0)] = 0;
    s.submission.covered[s.submission.index(x, 1)] = 0;
  }
  const Comparison c = compare(s.inputs(0));
  EXPECT_EQ(c.compared, static_cast<std::size_t>(kSize * (kSize - 2)));
  EXPECT_EQ(c.failed, c.compared);
  EXPECT_DOUBLE_EQ(c.fail_fraction(), 1.0);
}

TEST(CompareMasks, UncoveredReferenceNeighboursDoNotExcuse) {
  // The submission matches the value of a neighbour the reference did not draw.
  Renders s = make(flat(0.5f), flat(0.5f));
  set(s.reference, 3, 4, 0.9f);
  s.reference.covered[s.reference.index(3, 4)] = 0;
  set(s.submission, 4, 4, 0.9f);
  EXPECT_EQ(compare(s.inputs(1)).failed, 1u);
}

TEST(CompareBase, SubtractingTheDarkRendersFromBothSides) {
  // Both renders carry a base; the submission's base is 0.3 brighter.
  const Image reference = flat(0.2f), reference_base = flat(0.0f);
  const Image submission = flat(0.5f), submission_base = flat(0.3f);
  const std::vector<float> t = tolerance_image(reference, tolerance(kTol));
  CompareInputs in;
  in.reference = &reference;
  in.submission = &submission;
  in.tolerance = &t;
  in.radius = 0;
  in.mode = ValueMode::contribution;
  EXPECT_EQ(compare(in).failed, reference.pixel_count()) << "without the bases they differ";
  in.reference_base = &reference_base;
  in.submission_base = &submission_base;
  const Comparison c = compare(in);
  EXPECT_EQ(c.failed, 0u);
  EXPECT_EQ(c.compared, reference.pixel_count());
}

TEST(CompareBase, BaseSubtractionStillFindsAWrongTerm) {
  const Image reference = flat(0.2f), reference_base = flat(0.1f);
  const Image submission = flat(0.5f), submission_base = flat(0.1f);
  const std::vector<float> t = tolerance_image(reference, tolerance(kTol));
  CompareInputs in{&reference,      &submission,      &t,     0, ValueMode::contribution,
                   &reference_base, &submission_base, nullptr};
  const Comparison c = compare(in);
  EXPECT_EQ(c.failed, reference.pixel_count());
  ASSERT_TRUE(c.worst.has_value());
  EXPECT_NEAR(c.worst->expected[0], 0.1f, 1e-6f);
  EXPECT_NEAR(c.worst->actual[0], 0.4f, 1e-6f);
}

TEST(CompareBase, NonFiniteBaseFails) {
  const Image reference = flat(0.2f), reference_base = flat(0.0f);
  const Image submission = flat(0.2f);
  Image submission_base = flat(0.0f);
  set(submission_base, 2, 2, std::numeric_limits<float>::quiet_NaN());
  const std::vector<float> t = tolerance_image(reference, tolerance(kTol));
  CompareInputs in{&reference,      &submission,      &t,     0, ValueMode::contribution,
                   &reference_base, &submission_base, nullptr};
  const Comparison c = compare(in);
  EXPECT_EQ(c.failed, 1u);
  EXPECT_EQ(c.non_finite, 1u);
}

// A w x w square of covered pixels with its top-left corner at (x0, y0).
Image square(int size, int x0, int y0, int w) {
  Image image(size, size);
  for (int y = y0; y < y0 + w; ++y)
    for (int x = x0; x < x0 + w; ++x) {
      image.covered[image.index(x, y)] = 1;
      set(image, x, y, 0.5f);
    }
  return image;
}

TEST(CompareCoverage, IdenticalCoverageMatches) {
  const Image a = square(16, 4, 4, 6);
  const CoverageComparison c = compare_coverage(a, a, 1);
  EXPECT_EQ(c.union_covered, 36u);
  EXPECT_EQ(c.mismatched, 0u);
  EXPECT_FALSE(c.worst_pixel.has_value());
  EXPECT_DOUBLE_EQ(c.mismatch_fraction(), 0.0);
}

TEST(CompareCoverage, OnePixelSilhouetteShiftIsExcusedWithRadiusOne) {
  const Image reference = square(16, 4, 4, 6);
  for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{1, 1}}) {
    const Image submission = square(16, 4 + dx, 4 + dy, 6);
    const CoverageComparison c = compare_coverage(reference, submission, 1);
    EXPECT_EQ(c.mismatched, 0u) << dx << "," << dy;
    EXPECT_GT(c.union_covered, 36u);
  }
}

TEST(CompareCoverage, OnePixelShiftCountsWithRadiusZero) {
  const Image reference = square(16, 4, 4, 6);
  const Image submission = square(16, 5, 4, 6);
  const CoverageComparison c = compare_coverage(reference, submission, 0);
  EXPECT_EQ(c.union_covered, 42u);
  EXPECT_EQ(c.mismatched, 12u);  // the column x = 4 (lost) and x = 10 (gained)
  ASSERT_TRUE(c.worst_pixel.has_value());
  EXPECT_EQ((*c.worst_pixel)[0], 4);  // the first in reading order
  EXPECT_EQ((*c.worst_pixel)[1], 4);
  EXPECT_TRUE(c.reference_covered_here);
}

TEST(CompareCoverage, ShiftedObjectIsNotExcused) {
  const Image reference = square(24, 2, 2, 8);
  const Image submission = square(24, 14, 2, 8);  // moved right by more than its width
  const CoverageComparison c = compare_coverage(reference, submission, 1);
  EXPECT_EQ(c.union_covered, 128u);
  // Only the 28 pixels on the reference square's border are near its silhouette; its 36
  // interior pixels and all 64 of the submission's are not.
  EXPECT_EQ(c.mismatched, 100u);
  EXPECT_GT(c.mismatch_fraction(), 0.25);
  ASSERT_TRUE(c.worst_pixel.has_value());
}

TEST(CompareCoverage, MissingObjectIsNotExcused) {
  const Image reference = square(16, 4, 4, 6);
  const Image submission(16, 16);
  const CoverageComparison c = compare_coverage(reference, submission, 1);
  EXPECT_EQ(c.union_covered, 36u);
  EXPECT_EQ(c.mismatched, 16u);  // the 4x4 interior, away from the silhouette
  ASSERT_TRUE(c.worst_pixel.has_value());
  EXPECT_TRUE(c.reference_covered_here);
}

}  // namespace
}  // namespace grader::judge

namespace grader::judge {
namespace {

TEST(CompareImages, ExcessSaysHowFarAndWhichWayEachFailingPixelIsOff) {
  Renders s = make(flat(0.5f), flat(0.5f));
  set_channel(s.submission, 1, 1, 0, 0.5f + kTol * 3);  // brighter, three tolerances off
  set_channel(s.submission, 5, 5, 2, 0.5f - kTol * 6);  // darker, six off
  set_channel(s.submission, 6, 2, 1, std::nanf(""));
  set_channel(s.submission, 2, 6, 1, 0.5f + kTol * 0.5f);  // within tolerance
  const Comparison c = compare(s.inputs(0));
  ASSERT_EQ(c.excess.size(), static_cast<std::size_t>(kSize * kSize));
  EXPECT_NEAR(c.excess[s.reference.index(1, 1)], 3.0f, 1e-3f);
  EXPECT_NEAR(c.excess[s.reference.index(5, 5)], -6.0f, 1e-3f);
  EXPECT_TRUE(std::isnan(c.excess[s.reference.index(6, 2)]));
  EXPECT_EQ(c.excess[s.reference.index(2, 6)], 0.0f);
  EXPECT_EQ(c.excess[s.reference.index(0, 0)], 0.0f);
}

}  // namespace
}  // namespace grader::judge

namespace grader::judge {
namespace {

TEST(CompareImages, AKeptReferenceViewGivesTheSameComparison) {
  Renders s = make(step(4), step(4));
  set_channel(s.submission, 2, 2, 0, 0.9f);
  set_channel(s.submission, 6, 1, 1, std::nanf(""));
  for (ValueMode mode : {ValueMode::display, ValueMode::contribution}) {
    const Comparison fresh = compare(s.inputs(1, mode));
    const ReferenceView view = prepare_reference(s.reference, nullptr, mode);
    CompareInputs kept = s.inputs(1, mode);
    kept.view = &view;
    const Comparison again = compare(kept);
    EXPECT_EQ(again.failed, fresh.failed);
    EXPECT_EQ(again.non_finite, fresh.non_finite);
    EXPECT_EQ(again.failing, fresh.failing);
    EXPECT_FLOAT_EQ(again.worst_excess, fresh.worst_excess);
  }
}

}  // namespace
}  // namespace grader::judge
