#include "judge/compare.h"

#include <algorithm>
#include <cmath>

namespace grader::judge {
namespace {

// The per-pixel helpers below are forced inline: GCC at -O2 called them, and the calls were a
// third of the comparison's time (perf, phong, a class).
[[gnu::always_inline]] inline float read(float value, ValueMode mode) {
  if (mode == ValueMode::display) return std::clamp(value, 0.0f, 1.0f);
  return std::min(value, 1.0f);
}

[[gnu::always_inline]] inline bool finite_rgb(const Image& image, std::size_t pixel) {
  const float* p = &image.rgba[pixel * 4];
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

// Channel by channel in scalars, not a loop over an array: the loop stored each channel alone and
// the caller read two of them back in one load, which stalled on every pixel (store-to-load
// forwarding; perf put 15% of the comparison on that one load).
[[gnu::always_inline]] inline std::array<float, 3> value_at(const Image& image, const Image* base,
                                                            std::size_t pixel, ValueMode mode) {
  // The base is taken away before the display's clamp: a picture that saturates with the base
  // added is still right without it.
  const float* p = &image.rgba[pixel * 4];
  float r = p[0], g = p[1], b = p[2];
  if (base != nullptr) {
    const float* q = &base->rgba[pixel * 4];
    r -= q[0];
    g -= q[1];
    b -= q[2];
  }
  return {read(r, mode), read(g, mode), read(b, mode)};
}

[[gnu::always_inline]] inline float max_channel_difference(const std::array<float, 3>& a,
                                                           const std::array<float, 3>& b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

}  // namespace

std::vector<float> tolerance_image(const Image& reference, const spec::Tolerance& tolerance,
                                   const std::vector<float>& sensitivity) {
  std::vector<float> out(reference.pixel_count(), std::max(tolerance.absolute, spec::kQuantizationFloor));
  if (sensitivity.size() == out.size())
    for (std::size_t i = 0; i < out.size(); ++i)
      if (std::isfinite(sensitivity[i])) out[i] += tolerance.sensitivity * sensitivity[i];
  return out;
}

std::vector<float> sensitivity_image(const Image& reference, const std::vector<Image>& perturbed) {
  std::vector<float> out(reference.pixel_count(), 0.0f);
  for (const Image& other : perturbed) {
    if (other.pixel_count() != out.size()) continue;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!reference.covered[i] || !other.covered[i]) continue;
      for (std::size_t c = 0; c < 3; ++c) {
        const float d =
            std::abs(std::min(reference.rgba[i * 4 + c], 1.0f) - std::min(other.rgba[i * 4 + c], 1.0f));
        if (std::isfinite(d)) out[i] = std::max(out[i], d);
      }
    }
  }
  return out;
}

std::vector<std::uint8_t> non_finite_mask(const Image& image) {
  std::vector<std::uint8_t> mask(image.pixel_count(), 0);
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = image.covered[i] && !finite_rgb(image, i) ? 1 : 0;
  return mask;
}

namespace {

// The largest 8-connected group of pixels whose excess is at least kFarBeyond in magnitude, or
// NaN (not finite), by a flood fill from each such pixel not yet in a group.
std::size_t largest_far_cluster(const std::vector<float>& excess, int width, int height) {
  auto far = [&](std::size_t i) { return std::isnan(excess[i]) || std::abs(excess[i]) >= kFarBeyond; };
  std::vector<std::uint8_t> seen(excess.size(), 0);
  std::vector<std::size_t> stack;
  std::size_t largest = 0;
  for (std::size_t start = 0; start < excess.size(); ++start) {
    if (seen[start] || !far(start)) continue;
    std::size_t size = 0;
    seen[start] = 1;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ++size;
      const int x = static_cast<int>(i % static_cast<std::size_t>(width));
      const int y = static_cast<int>(i / static_cast<std::size_t>(width));
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const std::size_t j = static_cast<std::size_t>(ny) * static_cast<std::size_t>(width) + nx;
          if (seen[j] || !far(j)) continue;
          seen[j] = 1;
          stack.push_back(j);
        }
    }
    largest = std::max(largest, size);
  }
  return largest;
}

// The largest channel difference of two colours as a display shows them, clamped to [0, 1].
float displayed_difference(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  float d = 0;
  for (int c = 0; c < 3; ++c)
    d = std::max(d, std::abs(std::clamp(a[c], 0.0f, 1.0f) - std::clamp(b[c], 0.0f, 1.0f)));
  return d;
}

}  // namespace

ReferenceView prepare_reference(const Image& reference, const Image* base, ValueMode mode, bool interior) {
  ReferenceView view;
  view.value.resize(reference.pixel_count());
  view.matchable.assign(reference.pixel_count(), 0);
  for (std::size_t j = 0; j < reference.pixel_count(); ++j) {
    if (!reference.covered[j] || !finite_rgb(reference, j)) continue;
    view.matchable[j] = 1;
    view.value[j] = value_at(reference, base, j, mode);
  }
  if (!interior) return view;
  view.interior.assign(reference.pixel_count(), 0);
  const int w = reference.width;
  for (int y = 1; y + 1 < reference.height; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      const std::uint8_t* above = &reference.covered[reference.index(x - 1, y - 1)];
      const std::uint8_t* row = above + w;
      const std::uint8_t* below = row + w;
      view.interior[reference.index(x, y)] =
          above[0] && above[1] && above[2] && row[0] && row[1] && row[2] && below[0] && below[1] && below[2];
    }
  return view;
}

namespace {

// For partial credit (report/score.cpp): how far off a failing pixel is for its size,
// |submission - reference| / max(|reference|, floor) on its largest channel, so that a dim pixel
// off by a little counts as much as a bright one off by as much of itself; 1 where the reference
// has nothing to match there.
float relative_error_at(const ReferenceView& view, std::size_t i, const std::array<float, 3>& actual, float floor) {
  if (!view.matchable[i]) return 1.0f;
  float worst = 0;
  for (std::size_t c = 0; c < 3; ++c)
    worst = std::max(worst, std::abs(actual[c] - view.value[i][c]) / std::max(std::abs(view.value[i][c]), floor));
  return worst;
}

// Whether the pixel and its 8 neighbours are covered in both renders: inside the object, where
// neither the silhouette nor the position allowance moves a value. The reference's half is
// ReferenceView::interior (which also keeps the 8 neighbours on the image).
[[gnu::always_inline]] inline bool inside(const ReferenceView& view, const Image& sub, std::size_t i) {
  if (!view.interior[i]) return false;
  const auto w = static_cast<std::size_t>(sub.width);
  const std::uint8_t* row = &sub.covered[i - 1];
  return row[-w] && row[1 - w] && row[2 - w] && row[0] && row[2] && row[w] && row[w + 1] && row[w + 2];
}

// The sums Comparison's bias is made of.
struct BiasSums {
  std::size_t pixels = 0;
  double difference = 0, magnitude = 0, above = 0, below = 0;
  // The pixel's three channels summed in float, then added to the sums in double: a quarter of
  // the double additions (each a link in a chain the loop waits on), no branch on the sign.
  [[gnu::always_inline]] void add(const std::array<float, 3>& expected, const std::array<float, 3>& actual) {
    ++pixels;
    float d_sum = 0, m_sum = 0, up = 0, down = 0;
    for (int c = 0; c < 3; ++c) {
      const float d = actual[c] - expected[c];
      d_sum += d;
      m_sum += std::abs(expected[c]);
      up += std::max(d, 0.0f);
      down += std::max(-d, 0.0f);
    }
    difference += d_sum;
    magnitude += m_sum;
    above += up;
    below += down;
  }
  void into(Comparison& c) const {
    c.bias_pixels = pixels;
    if (pixels == 0 || magnitude <= 0) return;
    c.bias = difference / magnitude;
    c.bias_agreeing = above + below > 0 ? std::max(above, below) / (above + below) : 0.0;
    c.bias_mean = std::abs(difference) / (3.0 * static_cast<double>(pixels));
  }
};

}  // namespace

// Longer than a screen on purpose: one pass over the pixels that does every per-pixel test
// (coverage, NaN, the tolerance with its edge allowance, the worst pixel) at once, the
// comparison's hot loop; split up, it would walk the image several times.
Comparison compare(const CompareInputs& in) {
  const Image& ref = *in.reference;
  const Image& sub = *in.submission;
  Comparison result;
  result.failing.assign(ref.pixel_count(), 0);
  result.excess.assign(ref.pixel_count(), 0.0f);
  const bool base_usable = in.reference_base != nullptr && in.submission_base != nullptr;
  const Image* ref_base = base_usable ? in.reference_base : nullptr;
  const Image* sub_base = base_usable ? in.submission_base : nullptr;
  // The reference as compared, read once (each pixel is a neighbour of up to (2r+1)^2 others),
  // or kept by the caller across submissions. Reading it all first measured faster than
  // reading it as needed, even for a comparison made once (diagnosis).
  ReferenceView made;
  if (in.view == nullptr) made = prepare_reference(ref, ref_base, in.mode, /*interior=*/in.visible_floor >= 0);
  const ReferenceView& view = in.view != nullptr ? *in.view : made;
  BiasSums bias;
  const float relative_floor = std::max(in.visible_floor, spec::kQuantizationFloor);
  for (int y = 0; y < ref.height; ++y) {
    for (int x = 0; x < ref.width; ++x) {
      const std::size_t i = ref.index(x, y);
      if (!ref.covered[i] || !sub.covered[i]) continue;
      if (in.ignore != nullptr && (*in.ignore)[i]) continue;
      ++result.compared;
      const bool shows = in.visible_floor >= 0 && view.matchable[i] &&
                         std::max({std::abs(view.value[i][0]), std::abs(view.value[i][1]),
                                   std::abs(view.value[i][2])}) > in.visible_floor;
      if (shows) ++result.support;
      const float tolerance = (*in.tolerance)[i];
      if (in.nan_matches_nan && !finite_rgb(sub, i) && !finite_rgb(ref, i)) continue;
      if (!finite_rgb(sub, i) || (sub_base && !finite_rgb(*sub_base, i))) {
        ++result.non_finite;
        ++result.failed;
        if (shows) ++result.failed_in_support;
        result.failing[i] = 1;
        result.visible_error += 1.0;
        result.excess[i] = std::nanf("");
        if (!result.first_non_finite) {
          const float nan = std::nanf("");
          PixelReport report{x, y, value_at(ref, ref_base, i, in.mode), {}, nan, tolerance};
          const float* p = &sub.rgba[i * 4];
          report.actual = {p[0], p[1], p[2]};
          result.first_non_finite = report;
        }
        continue;
      }
      const std::array<float, 3> actual = value_at(sub, sub_base, i, in.mode);
      if (in.visible_floor >= 0 && !result.submission_shows &&
          std::max({std::abs(actual[0]), std::abs(actual[1]), std::abs(actual[2])}) > in.visible_floor)
        result.submission_shows = true;
      if (shows && tolerance <= 2 * in.visible_floor && inside(view, sub, i))
        bias.add(view.value[i], actual);
      // Position deviation: the pixel matches if any reference pixel within the radius does.
      // Most match the pixel itself, so it is tried first.
      float best = std::numeric_limits<float>::infinity();
      if (view.matchable[i]) best = max_channel_difference(view.value[i], actual);
      for (int dy = -in.radius; dy <= in.radius && best > tolerance; ++dy) {
        for (int dx = -in.radius; dx <= in.radius; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= ref.width || ny >= ref.height) continue;
          const std::size_t j = ref.index(nx, ny);
          if (!view.matchable[j]) continue;
          const float d = max_channel_difference(view.value[j], actual);
          best = std::min(best, d);
          if (best <= tolerance) break;
        }
      }
      if (best <= tolerance) continue;
      ++result.failed;
      if (shows) ++result.failed_in_support;
      result.failing[i] = 1;
      result.relative_error += relative_error_at(view, i, actual, relative_floor);
      const float excess = best - tolerance;
      const std::array<float, 3> expected = value_at(ref, ref_base, i, in.mode);
      result.visible_error += displayed_difference(expected, actual);
      const float brighter = (actual[0] + actual[1] + actual[2]) - (expected[0] + expected[1] + expected[2]);
      result.excess[i] = std::copysign(best / tolerance, brighter);
      if (!result.worst || excess > result.worst_excess) {
        result.worst_excess = excess;
        result.worst =
            PixelReport{x, y, expected, actual, max_channel_difference(expected, actual), tolerance};
      }
    }
  }
  if (result.failed > 0)
    result.largest_far_cluster = largest_far_cluster(result.excess, ref.width, ref.height);
  bias.into(result);
  return result;
}

CoverageComparison compare_coverage(const Image& reference, const Image& submission, int radius) {
  CoverageComparison result;
  for (int y = 0; y < reference.height; ++y) {
    for (int x = 0; x < reference.width; ++x) {
      const std::size_t i = reference.index(x, y);
      const bool r = reference.covered[i] != 0, s = submission.covered[i] != 0;
      if (r || s) ++result.union_covered;
      if (r == s) continue;
      // Excused when the reference's silhouette passes within the radius.
      bool near_edge = false;
      for (int dy = -radius; dy <= radius && !near_edge; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= reference.width || ny >= reference.height) continue;
          if ((reference.covered[reference.index(nx, ny)] != 0) != r) {
            near_edge = true;
            break;
          }
        }
      if (near_edge) continue;
      ++result.mismatched;
      if (!result.worst_pixel) {
        result.worst_pixel = std::array<int, 2>{x, y};
        result.reference_covered_here = r;
      }
    }
  }
  return result;
}

}  // namespace grader::judge
