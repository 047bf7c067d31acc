// compare() takes a fast path for the pixels within tolerance of their own reference pixel and
// the step-by-step definition for the rest (judge/compare.cpp). These tests hold it to that
// definition, written out here in plain scalar code as it stood before the fast path, on images
// made to be hard (and the largest far cluster against a flood fill): values a hair either side of the tolerance, NaN and Inf in every input,
// overflowing bases, negative light, holes in the coverage, ignore masks, a visible floor, a
// kept view or none, a tolerance image or a uniform one, giving up early or not.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/image.h"
#include "judge/compare.h"
#include "spec/task.h"

namespace grader::judge {
namespace {

// ---- The definition: one pixel at a time, every test in order. ----

float read(float value, ValueMode mode) {
  if (mode == ValueMode::display) return std::clamp(value, 0.0f, 1.0f);
  return std::min(value, 1.0f);
}

bool finite_rgb(const Image& image, std::size_t i) {
  const float* p = &image.rgba[i * 4];
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

std::array<float, 3> value_at(const Image& image, const Image* base, std::size_t i, ValueMode mode) {
  std::array<float, 3> v{};
  for (std::size_t c = 0; c < 3; ++c)
    v[c] = read(image.rgba[i * 4 + c] - (base ? base->rgba[i * 4 + c] : 0.0f), mode);
  return v;
}

float max_difference(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

float max_magnitude(const std::array<float, 3>& a) {
  return std::max({std::abs(a[0]), std::abs(a[1]), std::abs(a[2])});
}

Comparison definition(const CompareInputs& in) {
  const Image& ref = *in.reference;
  const Image& sub = *in.submission;
  const bool based = in.reference_base && in.submission_base;
  const Image* rb = based ? in.reference_base : nullptr;
  const Image* sb = based ? in.submission_base : nullptr;
  const std::size_t n = ref.pixel_count();
  auto matchable = [&](std::size_t j) { return ref.covered[j] && finite_rgb(ref, j); };
  auto tolerance_at = [&](std::size_t i) { return in.tolerance ? (*in.tolerance)[i] : in.uniform_tolerance; };
  auto inside = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= ref.width || ny >= ref.height) return false;
        if (!ref.covered[ref.index(nx, ny)] || !sub.covered[ref.index(nx, ny)]) return false;
      }
    return true;
  };
  Comparison r;
  std::vector<std::uint8_t> failing(n, 0);
  std::vector<float> excess(n, 0.0f);
  double d_sum = 0, m_sum = 0, up = 0, down = 0;
  std::size_t bias_pixels = 0;
  const float relative_floor = std::max(in.visible_floor, spec::kQuantizationFloor);
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x) {
      const std::size_t i = ref.index(x, y);
      if (!ref.covered[i] || !sub.covered[i] || (in.ignore && (*in.ignore)[i])) continue;
      ++r.compared;
      const std::array<float, 3> expected = value_at(ref, rb, i, in.mode);
      const bool shows = in.visible_floor >= 0 && matchable(i) && max_magnitude(expected) > in.visible_floor;
      if (shows) ++r.support;
      const float tolerance = tolerance_at(i);
      if (in.nan_matches_nan && !finite_rgb(sub, i) && !finite_rgb(ref, i)) continue;
      if (!finite_rgb(sub, i) || (sb && !finite_rgb(*sb, i))) {
        ++r.non_finite, ++r.failed;
        if (shows) ++r.failed_in_support;
        failing[i] = 1;
        r.visible_error += 1.0;
        excess[i] = std::nanf("");
        if (!r.first_non_finite) {
          const float* p = &sub.rgba[i * 4];
          r.first_non_finite = PixelReport{x, y, expected, {p[0], p[1], p[2]}, std::nanf(""), tolerance};
        }
        continue;
      }
      const std::array<float, 3> actual = value_at(sub, sb, i, in.mode);
      if (in.visible_floor >= 0 && max_magnitude(actual) > in.visible_floor) r.submission_shows = true;
      if (shows && tolerance <= 2 * in.visible_floor && inside(x, y)) {
        ++bias_pixels;
        float d3 = 0, m3 = 0, up3 = 0, down3 = 0;
        for (std::size_t c = 0; c < 3; ++c) {
          const float d = actual[c] - expected[c];
          d3 += d, m3 += std::abs(expected[c]), up3 += std::max(d, 0.0f), down3 += std::max(-d, 0.0f);
        }
        d_sum += d3, m_sum += m3, up += up3, down += down3;
      }
      float best = matchable(i) ? max_difference(expected, actual) : std::numeric_limits<float>::infinity();
      for (int dy = -in.radius; dy <= in.radius && best > tolerance; ++dy)
        for (int dx = -in.radius; dx <= in.radius && best > tolerance; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= ref.width || ny >= ref.height) continue;
          const std::size_t j = ref.index(nx, ny);
          if (matchable(j)) best = std::min(best, max_difference(value_at(ref, rb, j, in.mode), actual));
        }
      if (best <= tolerance) continue;
      ++r.failed;
      if (shows) ++r.failed_in_support;
      failing[i] = 1;
      float relative = 1.0f;
      if (matchable(i)) {
        relative = 0;
        for (std::size_t c = 0; c < 3; ++c)
          relative = std::max(relative, std::abs(actual[c] - expected[c]) /
                                            std::max(std::abs(expected[c]), relative_floor));
      }
      r.relative_error += relative;
      float shown = 0;
      for (std::size_t c = 0; c < 3; ++c)
        shown = std::max(shown, std::abs(std::clamp(expected[c], 0.0f, 1.0f) - std::clamp(actual[c], 0.0f, 1.0f)));
      r.visible_error += shown;
      const float brighter = (actual[0] + actual[1] + actual[2]) - (expected[0] + expected[1] + expected[2]);
      excess[i] = std::copysign(best / tolerance, brighter);
      if (!r.worst || best - tolerance > r.worst_excess) {
        r.worst_excess = best - tolerance;
        r.worst = PixelReport{x, y, expected, actual, max_difference(expected, actual), tolerance};
      }
    }
  if (r.failed > 0) {
    r.failing = failing;
    r.excess = excess;
    // The largest 8-connected group of far pixels, by a flood fill from each.
    auto far = [&](std::size_t i) { return std::isnan(excess[i]) || std::abs(excess[i]) >= kFarBeyond; };
    std::vector<std::uint8_t> seen(n, 0);
    for (std::size_t start = 0; start < n; ++start) {
      if (seen[start] || !far(start)) continue;
      std::vector<std::size_t> stack{start};
      seen[start] = 1;
      std::size_t size = 0;
      while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        ++size;
        const int x = static_cast<int>(i % static_cast<std::size_t>(ref.width));
        const int y = static_cast<int>(i / static_cast<std::size_t>(ref.width));
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= ref.width || ny >= ref.height) continue;
            const std::size_t j = ref.index(nx, ny);
            if (!seen[j] && far(j)) {
              seen[j] = 1;
              stack.push_back(j);
            }
          }
      }
      r.largest_far_cluster = std::max(r.largest_far_cluster, size);
    }
  }
  r.bias_pixels = bias_pixels;
  // NaN in the reference's base makes the sums NaN, and the bias NaN (not 0: "m_sum <= 0" is false).
  if (bias_pixels > 0 && !(m_sum <= 0)) {
    r.bias = d_sum / m_sum;
    r.bias_agreeing = up + down > 0 ? std::max(up, down) / (up + down) : 0.0;
    r.bias_mean = std::abs(d_sum) / (3.0 * static_cast<double>(bias_pixels));
  }
  return r;
}

// ---- Hard images. ----

struct Case {
  Image reference, submission, reference_base, submission_base;
  std::vector<float> tolerance;
  std::vector<std::uint8_t> ignore;
};

// A value drawn to be hard: exactly the reference, a hair inside or outside the tolerance, far,
// negative, above 1, or not finite.
float hard_value(std::mt19937& rng, float near, float tolerance) {
  const float hair = tolerance * 1e-3f;
  switch (std::uniform_int_distribution<int>(0, 11)(rng)) {
    case 0: return near;
    case 1: return near + tolerance;
    case 2: return near - tolerance + hair;
    case 3: return near + tolerance + hair;
    case 4: return near - 3 * tolerance;
    case 5: return -0.2f;
    case 6: return 1.7f;
    case 7: return std::uniform_int_distribution<int>(0, 1)(rng) ? std::nanf("") : std::numeric_limits<float>::infinity();
    case 8: return -std::numeric_limits<float>::infinity();
    case 9: return 3e38f;
    default: return near + std::uniform_real_distribution<float>(-tolerance, tolerance)(rng);
  }
}

Case hard_case(std::uint32_t seed, int w, int h) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Case c{Image(w, h), Image(w, h), Image(w, h), Image(w, h), {}, {}};
  const float t = 0.0625f;
  for (std::size_t i = 0; i < c.reference.pixel_count(); ++i) {
    // A disc with ragged edges and a few holes, covered in both, one or neither.
    const int x = static_cast<int>(i % static_cast<std::size_t>(w)), y = static_cast<int>(i / static_cast<std::size_t>(w));
    const float dx = static_cast<float>(x) - static_cast<float>(w) / 2, dy = static_cast<float>(y) - static_cast<float>(h) / 2;
    const bool disc = dx * dx + dy * dy < static_cast<float>(w * h) / 5;
    c.reference.covered[i] = disc && unit(rng) > 0.03f;
    c.submission.covered[i] = (disc && unit(rng) > 0.03f) || unit(rng) < 0.02f;
    c.reference_base.covered[i] = c.reference.covered[i];
    c.submission_base.covered[i] = c.submission.covered[i];
    const float smooth = 0.5f + 0.4f * std::sin(0.3f * static_cast<float>(x)) * std::cos(0.2f * static_cast<float>(y));
    for (std::size_t k = 0; k < 4; ++k) {
      const bool rare = unit(rng) < 0.01f;
      c.reference.rgba[i * 4 + k] = rare ? hard_value(rng, smooth, t) : smooth + 0.01f * static_cast<float>(k);
      c.reference_base.rgba[i * 4 + k] = unit(rng) < 0.01f ? hard_value(rng, 0.05f, t) : 0.05f;
      c.submission_base.rgba[i * 4 + k] = unit(rng) < 0.01f ? hard_value(rng, 0.05f, t) : 0.05f;
      c.submission.rgba[i * 4 + k] = unit(rng) < 0.6f ? c.reference.rgba[i * 4 + k] + unit(rng) * t * 0.5f
                                                      : hard_value(rng, c.reference.rgba[i * 4 + k], t);
    }
  }
  c.tolerance.resize(c.reference.pixel_count());
  for (float& v : c.tolerance) v = unit(rng) < 0.7f ? t : t * (1 + 4 * unit(rng));
  c.ignore.resize(c.reference.pixel_count());
  for (auto& v : c.ignore) v = unit(rng) < 0.05f;
  return c;
}

void expect_same(const Comparison& a, const Comparison& b) {
  EXPECT_EQ(a.compared, b.compared);
  EXPECT_EQ(a.failed, b.failed);
  EXPECT_EQ(a.non_finite, b.non_finite);
  EXPECT_EQ(a.support, b.support);
  EXPECT_EQ(a.failed_in_support, b.failed_in_support);
  EXPECT_EQ(a.submission_shows, b.submission_shows);
  EXPECT_EQ(a.failing, b.failing);
  EXPECT_EQ(a.largest_far_cluster, b.largest_far_cluster);
  ASSERT_EQ(a.excess.size(), b.excess.size());
  for (std::size_t i = 0; i < a.excess.size(); ++i)
    if (!std::isnan(a.excess[i]) || !std::isnan(b.excess[i])) {
      EXPECT_EQ(a.excess[i], b.excess[i]) << i;
    }
  // The sums are made in the same order, so they are equal to the last bit.
  EXPECT_EQ(a.visible_error, b.visible_error);
  EXPECT_EQ(a.relative_error, b.relative_error);
  EXPECT_EQ(a.worst_excess, b.worst_excess);
  ASSERT_EQ(a.worst.has_value(), b.worst.has_value());
  if (a.worst) {
    EXPECT_EQ(a.worst->x, b.worst->x);
    EXPECT_EQ(a.worst->y, b.worst->y);
  }
  ASSERT_EQ(a.first_non_finite.has_value(), b.first_non_finite.has_value());
  if (a.first_non_finite) {
    EXPECT_EQ(a.first_non_finite->x, b.first_non_finite->x);
    EXPECT_EQ(a.first_non_finite->y, b.first_non_finite->y);
  }
  EXPECT_EQ(a.bias_pixels, b.bias_pixels);
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  EXPECT_PRED2(same, a.bias, b.bias);
  EXPECT_PRED2(same, a.bias_agreeing, b.bias_agreeing);
  EXPECT_PRED2(same, a.bias_mean, b.bias_mean);
}

TEST(CompareFastPath, GivesWhatTheDefinitionGivesOnHardImagesInEveryConfiguration) {
  std::size_t configurations = 0, failed_pixels = 0, accepted = 0, biased = 0, clustered = 0, gave_up = 0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    // Widths that are not a multiple of 8 (the background is skipped 8 pixels at a time).
    const Case c = hard_case(seed, seed % 2 ? 37 : 40, 29);
    for (ValueMode mode : {ValueMode::display, ValueMode::contribution})
      for (bool based : {false, true})
        for (bool kept_view : {false, true})
          for (bool uniform : {false, true})
            for (float floor : {-1.0f, 0.04f, 0.6f})
              for (bool ignore : {false, true})
                for (bool nan_matches_nan : {false, true})
                  for (int radius : {0, 1, 2}) {
                    CompareInputs in;
                    in.reference = &c.reference;
                    in.submission = &c.submission;
                    in.mode = mode;
                    in.radius = radius;
                    if (based) {
                      in.reference_base = &c.reference_base;
                      in.submission_base = &c.submission_base;
                    }
                    in.tolerance = uniform ? nullptr : &c.tolerance;
                    in.uniform_tolerance = 0.0625f;
                    in.visible_floor = floor;
                    in.ignore = ignore ? &c.ignore : nullptr;
                    in.nan_matches_nan = nan_matches_nan;
                    const ReferenceView view = prepare_reference(c.reference, in.reference_base, mode);
                    if (kept_view) in.view = &view;
                    SCOPED_TRACE(testing::Message() << "seed " << seed << " mode " << static_cast<int>(mode)
                                                    << " base " << based << " view " << kept_view << " uniform "
                                                    << uniform << " floor " << floor << " ignore " << ignore
                                                    << " nan=nan " << nan_matches_nan << " radius " << radius);
                    const Comparison fast = compare(in);
                    const Comparison defined = definition(in);
                    expect_same(fast, defined);
                    // Giving up early (the diagnosis's question: more than this share failed?)
                    // gives the same answer, and the whole comparison when it does not give up.
                    for (double share : {0.01, 0.3, 0.9}) {
                      CompareInputs quick = in;
                      quick.give_up_above = share;
                      const Comparison q = compare(quick);
                      EXPECT_EQ(q.fail_fraction() > share, defined.fail_fraction() > share) << share;
                      if (q.gave_up) {
                        EXPECT_EQ(q.compared, defined.compared);
                        EXPECT_LE(q.failed, defined.failed);
                        gave_up += 1;
                      } else {
                        expect_same(q, defined);
                      }
                    }
                    ++configurations;
                    failed_pixels += fast.failed;
                    accepted += fast.compared - fast.failed;
                    biased += fast.bias_pixels;
                    clustered += fast.largest_far_cluster > 1 && fast.largest_far_cluster < fast.failed;
                  }
  }
  // The cases exercise both paths, and a good share of each.
  EXPECT_EQ(configurations, 6u * 2 * 2 * 2 * 2 * 3 * 2 * 2 * 3);
  EXPECT_GT(failed_pixels, configurations * 50);
  EXPECT_GT(accepted, configurations * 200);
  EXPECT_GT(biased, configurations * 20);
  EXPECT_GT(clustered, configurations / 2);  // groups of many shapes, not one blob
  EXPECT_GT(gave_up, configurations / 2);
  EXPECT_LT(gave_up, configurations * 3);
}

// A submission within tolerance everywhere takes the fast path at every pixel: what it counts
// there (light shown, the bias) is counted all the same.
TEST(CompareFastPath, APictureWithinToleranceEverywhereStillShowsLightAndItsBias) {
  Image reference(16, 16), submission(16, 16);
  for (std::size_t i = 0; i < reference.pixel_count(); ++i) {
    reference.covered[i] = submission.covered[i] = 1;
    for (std::size_t c = 0; c < 3; ++c) {
      reference.rgba[i * 4 + c] = 0.5f;
      submission.rgba[i * 4 + c] = 0.52f;
    }
  }
  CompareInputs in;
  in.reference = &reference;
  in.submission = &submission;
  in.uniform_tolerance = 0.05f;
  in.visible_floor = 0.04f;
  in.mode = ValueMode::contribution;
  const Comparison c = compare(in);
  EXPECT_EQ(c.failed, 0u);
  EXPECT_TRUE(c.submission_shows);
  EXPECT_EQ(c.support, 256u);
  EXPECT_EQ(c.bias_pixels, 14u * 14u);  // inside the object: not on its border
  EXPECT_NEAR(c.bias, 0.04, 1e-5);
  EXPECT_DOUBLE_EQ(c.bias_agreeing, 1.0);
  expect_same(c, definition(in));
}

// compare_coverage() skips eight pixels at once where both renders cover the same of them; the
// definition looks at every pixel. Widths that are and are not multiples of eight, coverage bytes
// other than 1 (anything not zero is covered), radius 0 to 2.
CoverageComparison coverage_definition(const Image& reference, const Image& submission, int radius) {
  CoverageComparison result;
  for (int y = 0; y < reference.height; ++y)
    for (int x = 0; x < reference.width; ++x) {
      const bool r = reference.covered[reference.index(x, y)] != 0;
      const bool s = submission.covered[submission.index(x, y)] != 0;
      if (r || s) ++result.union_covered;
      if (r == s) continue;
      bool near_edge = false;
      for (int ny = y - radius; ny <= y + radius; ++ny)
        for (int nx = x - radius; nx <= x + radius; ++nx)
          if (nx >= 0 && ny >= 0 && nx < reference.width && ny < reference.height &&
              (reference.covered[reference.index(nx, ny)] != 0) != r)
            near_edge = true;
      if (near_edge) continue;
      ++result.mismatched;
      if (!result.worst_pixel) {
        result.worst_pixel = std::array<int, 2>{x, y};
        result.reference_covered_here = r;
      }
    }
  return result;
}

TEST(CompareFastPath, CoverageGivesWhatTheDefinitionGives) {
  std::mt19937 random(7);
  const std::uint8_t bytes[] = {0, 1, 2, 0x80, 0x7f, 0xff};
  int configurations = 0;
  for (const int width : {5, 8, 13, 16, 31}) {
    for (const int height : {1, 6}) {
      for (int trial = 0; trial < 12; ++trial) {
        Image reference(width, height), submission(width, height);
        // A disc, then holes and specks of either render, some pixels of both the same.
        for (int y = 0; y < height; ++y)
          for (int x = 0; x < width; ++x) {
            const std::size_t i = reference.index(x, y);
            const bool inside_disc = (x - width / 2) * (x - width / 2) * 4 < width * width;
            reference.covered[i] = inside_disc ? bytes[1 + random() % 5] : 0;
            submission.covered[i] = reference.covered[i];
            const unsigned roll = static_cast<unsigned>(random() % 10);
            if (trial > 0 && roll == 0) submission.covered[i] = submission.covered[i] ? 0 : bytes[random() % 6];
            if (trial > 0 && roll == 1) reference.covered[i] = bytes[random() % 6];
          }
        for (const int radius : {0, 1, 2}) {
          const CoverageComparison fast = compare_coverage(reference, submission, radius);
          const CoverageComparison slow = coverage_definition(reference, submission, radius);
          EXPECT_EQ(fast.union_covered, slow.union_covered) << width << "x" << height << " trial " << trial;
          EXPECT_EQ(fast.mismatched, slow.mismatched) << width << "x" << height << " trial " << trial;
          EXPECT_EQ(fast.worst_pixel, slow.worst_pixel) << width << "x" << height << " trial " << trial;
          EXPECT_EQ(fast.reference_covered_here, slow.reference_covered_here);
          ++configurations;
        }
      }
    }
  }
  EXPECT_EQ(configurations, 5 * 2 * 12 * 3);
}

}  // namespace
}  // namespace grader::judge
