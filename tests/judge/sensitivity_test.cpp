// Tests for the numeric-sensitivity part of the tolerance (judge/compare): sensitivity_image
// takes, per pixel, the largest change of the reference under its perturbations, and
// tolerance_image opens the absolute allowance by `sensitivity` times that change.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/image.h"
#include "judge/compare.h"
#include "spec/task.h"

namespace grader::judge {
namespace {

// A 4 x 1 image, every pixel covered, grey levels as given.
Image row(std::vector<float> values) {
  Image image(static_cast<int>(values.size()), 1);
  for (std::size_t i = 0; i < values.size(); ++i) {
    image.covered[i] = 1;
    for (std::size_t c = 0; c < 3; ++c) image.rgba[i * 4 + c] = values[i];
    image.rgba[i * 4 + 3] = 1.0f;
  }
  return image;
}

TEST(SensitivityImage, IsTheLargestChangeOfAnyPerturbationPerPixel) {
  const Image reference = row({0.5f, 0.5f, 0.5f, 0.5f});
  Image first = row({0.5f, 0.6f, 0.45f, 0.5f});
  Image second = row({0.5f, 0.52f, 0.3f, 0.5f});
  second.rgba[3 * 4 + 1] = 0.9f;  // one channel is enough
  const std::vector<float> s = sensitivity_image(reference, {first, second});
  ASSERT_EQ(s.size(), 4u);
  EXPECT_FLOAT_EQ(s[0], 0.0f);  // stable
  EXPECT_NEAR(s[1], 0.1f, 1e-6f);
  EXPECT_NEAR(s[2], 0.2f, 1e-6f);
  EXPECT_NEAR(s[3], 0.4f, 1e-6f);
}

TEST(SensitivityImage, ValuesAboveOneChangeNothingAViewerSees) {
  // Above 1 the display saturates: a highlight going from 3 to 5 is no change.
  const std::vector<float> s = sensitivity_image(row({3.0f, 0.8f}), {row({5.0f, 1.7f})});
  EXPECT_FLOAT_EQ(s[0], 0.0f);
  EXPECT_NEAR(s[1], 0.2f, 1e-6f);
}

TEST(SensitivityImage, CoverageChangesAndNonFiniteValuesCountAsUnchanged) {
  const Image reference = row({0.2f, 0.2f, 0.2f, 0.2f});
  Image other = row({0.9f, 0.9f, std::numeric_limits<float>::quiet_NaN(), 0.6f});
  other.covered[0] = 0;  // the silhouette moved: coverage has its own allowance
  Image uncovered_reference = reference;
  uncovered_reference.covered[1] = 0;
  const std::vector<float> s = sensitivity_image(uncovered_reference, {other});
  EXPECT_FLOAT_EQ(s[0], 0.0f);
  EXPECT_FLOAT_EQ(s[1], 0.0f);
  EXPECT_FLOAT_EQ(s[2], 0.0f);  // never NaN, never opens the tolerance to everything
  EXPECT_NEAR(s[3], 0.4f, 1e-6f);
  for (float v : s) EXPECT_TRUE(std::isfinite(v));
}

TEST(SensitivityImage, APerturbationOfAnotherSizeIsLeftOut) {
  const std::vector<float> s = sensitivity_image(row({0.2f, 0.2f}), {row({0.9f, 0.9f, 0.9f})});
  EXPECT_EQ(s, (std::vector<float>{0.0f, 0.0f}));
}

TEST(SensitivityTolerance, OpensTheAbsoluteAllowanceBySensitivityTimesTheChange) {
  spec::Tolerance tolerance;
  tolerance.absolute = 0.01f;
  tolerance.sensitivity = 2.0f;
  const std::vector<float> t = tolerance_image(row({0.5f, 0.5f, 0.5f}), tolerance,
                                               {0.0f, 0.05f, std::numeric_limits<float>::infinity()});
  EXPECT_FLOAT_EQ(t[0], 0.01f);
  EXPECT_FLOAT_EQ(t[1], 0.01f + 2.0f * 0.05f);
  EXPECT_FLOAT_EQ(t[2], 0.01f);  // a non-finite sensitivity adds nothing
  tolerance.sensitivity = 0.0f;  // turned off
  EXPECT_FLOAT_EQ(tolerance_image(row({0.5f}), tolerance, {0.3f})[0], 0.01f);
  tolerance.absolute = 0.0f;  // never below what a display can show
  EXPECT_FLOAT_EQ(tolerance_image(row({0.5f}), tolerance, {})[0], spec::kQuantizationFloor);
}

}  // namespace
}  // namespace grader::judge
