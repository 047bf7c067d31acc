#include "judge/compare.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace grader::judge {
namespace {

// The per-pixel helpers below are forced inline: GCC at -O2 called them, and the calls were a
// third of the comparison's time (perf, phong, a class).
[[gnu::always_inline]] inline float read(float value, ValueMode mode) {
  if (mode == ValueMode::display) return std::clamp(value, 0.0f, 1.0f);
  return std::min(value, 1.0f);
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

}  // namespace

std::vector<float> tolerance_image(const Image& reference, const spec::Tolerance& tolerance,
                                   const std::vector<float>& sensitivity) {
  std::vector<float> out(reference.pixel_count(), uniform_tolerance(tolerance));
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

namespace {

// The largest 8-connected group of pixels whose excess is at least kFarBeyond in magnitude, or
// NaN (not finite). Row by row, as runs of such pixels: a run joins the runs of the row above
// that touch it (overlapping, or diagonally at an end), kept as a union-find over the runs. A
// failing picture is a few runs a row, so this walks the excess once and does little else (a
// flood fill from each pixel measured a third of a failing comparison).
std::size_t largest_far_cluster(const std::vector<float>& excess, int width, int height) {
  auto far = [&](std::size_t i) { return std::isnan(excess[i]) || std::abs(excess[i]) >= kFarBeyond; };
  struct Run {
    int first, last;  // columns, inclusive
  };
  std::vector<Run> runs;
  std::vector<std::size_t> parent, size;
  auto root = [&](std::size_t r) {
    while (parent[r] != r) r = parent[r] = parent[parent[r]];
    return r;
  };
  std::size_t above_begin = 0, above_end = 0;  // the runs of the row above
  for (int y = 0; y < height; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    const std::size_t row_begin = runs.size();
    std::size_t above = above_begin;
    for (int x = 0; x < width; ++x) {
      if (!far(row + static_cast<std::size_t>(x))) continue;
      const int first = x;
      while (x + 1 < width && far(row + static_cast<std::size_t>(x) + 1)) ++x;
      const std::size_t r = runs.size();
      runs.push_back({first, x});
      parent.push_back(r);
      size.push_back(static_cast<std::size_t>(x - first + 1));
      // The runs above that end left of this one's reach touch no later run either.
      while (above < above_end && runs[above].last + 1 < first) ++above;
      for (std::size_t a = above; a < above_end && runs[a].first <= x + 1; ++a) {
        const std::size_t ra = root(a), rr = root(r);
        if (ra == rr) continue;
        parent[rr] = ra;
        size[ra] += size[rr];
      }
    }
    above_begin = row_begin;
    above_end = runs.size();
  }
  std::size_t largest = 0;
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (parent[r] == r) largest = std::max(largest, size[r]);
  return largest;
}

}  // namespace

ReferenceView prepare_reference(const Image& reference, const Image* base, ValueMode mode, bool interior) {
  ReferenceView view;
  view.value.resize(reference.pixel_count());
  view.matchable.assign(reference.pixel_count(), 0);
  for (std::size_t j = 0; j < reference.pixel_count(); ++j) {
    if (!reference.covered[j] || !reference.finite_at(j)) continue;
    view.matchable[j] = 1;
    const std::array<float, 3> v = value_at(reference, base, j, mode);
    view.value[j] = {v[0], v[1], v[2], 0.0f};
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

// The fast path's arithmetic: one pixel's RGBA in one vector of four floats (GCC's and Clang's
// vector extension, SSE on x86-64, NEON on ARM), the same IEEE operations per channel as the
// scalar helpers above, so both give the same bits.
using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));

[[gnu::always_inline]] inline F4 load4(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <ValueMode kMode>
[[gnu::always_inline]] inline F4 read4(F4 v) {
  const F4 one{1.0f, 1.0f, 1.0f, 1.0f};
  if constexpr (kMode == ValueMode::display) {
    const F4 zero{};
    v = v < zero ? zero : v;
  }
  return v > one ? one : v;
}

[[gnu::always_inline]] inline F4 abs4(F4 v) { return reinterpret_cast<F4>(reinterpret_cast<I4>(v) & 0x7fffffff); }

// As std::max({r, g, b}) picks, NaN included: the first of the largest by operator<.
[[gnu::always_inline]] inline float max3(F4 v) {
  float m = v[0];
  if (m < v[1]) m = v[1];
  if (m < v[2]) m = v[2];
  return m;
}

// As a running std::max from 0 over red, green and blue picks: a NaN channel is passed over.
[[gnu::always_inline]] inline float max3_from_zero(F4 v) {
  float m = 0;
  m = std::max(m, v[0]);
  m = std::max(m, v[1]);
  return std::max(m, v[2]);
}

// The reference as one comparison reads it: from a ReferenceView (kView), or straight from the
// images (a comparison made once: the diagnosis's, with a mistake's render as the reference).
template <ValueMode kMode, bool kBase, bool kView>
struct ReferenceReader {
  const Image& image;
  const Image* base;
  const ReferenceView* view;

  [[gnu::always_inline]] bool matchable(std::size_t j) const {
    if constexpr (kView) return view->matchable[j] != 0;
    return image.covered[j] && image.finite_at(j);
  }
  // Only where matchable.
  [[gnu::always_inline]] std::array<float, 3> value(std::size_t j) const {
    if constexpr (kView) return {view->value[j][0], view->value[j][1], view->value[j][2]};
    return value_at(image, kBase ? base : nullptr, j, kMode);
  }
  [[gnu::always_inline]] F4 value4(std::size_t j) const {
    if constexpr (kView) return load4(view->value[j].data());
    F4 v = load4(&image.rgba[j * 4]);
    if constexpr (kBase) v -= load4(&base->rgba[j * 4]);
    return read4<kMode>(v);
  }
};

// Longer than a screen on purpose: one pass over the pixels that does every per-pixel test
// (coverage, NaN, the tolerance with its edge allowance, the worst pixel) at once, the
// comparison's hot loop; split up, it would walk the image several times. Most pixels take the
// fast path: both covered, finite, and within tolerance of the reference's own pixel, decided
// without a branch per channel; the rest take the slow path, which is the whole definition.
template <ValueMode kMode, bool kBase, bool kView>
Comparison compare_pixels(const CompareInputs& in, const ReferenceView* view) {
  const Image& ref = *in.reference;
  const Image& sub = *in.submission;
  const Image* ref_base = kBase ? in.reference_base : nullptr;
  const Image* sub_base = kBase ? in.submission_base : nullptr;
  const ReferenceReader<kMode, kBase, kView> reference{ref, ref_base, view};
  Comparison result;
  BiasSums bias;
  const bool has_floor = in.visible_floor >= 0;
  // Above every value when there is no floor: nothing shows, no bias is summed.
  const float floor = has_floor ? in.visible_floor : std::numeric_limits<float>::infinity();
  const float relative_floor = std::max(in.visible_floor, spec::kQuantizationFloor);
  // A uniform tolerance is read with a stride of 0.
  const float* tolerances = in.tolerance != nullptr ? in.tolerance->data() : &in.uniform_tolerance;
  const std::size_t tolerance_stride = in.tolerance != nullptr ? 1 : 0;
  const std::uint8_t* ignore = in.ignore != nullptr ? in.ignore->data() : nullptr;
  const std::size_t pixels = ref.pixel_count();

  // A pixel that failed, or that the fast path could not accept: the definition, step by step.
  auto slow = [&](std::size_t i, int x, int y, bool shows, float tolerance) {
    auto fail_here = [&] {
      if (result.failing.empty()) {
        result.failing.assign(pixels, 0);
        result.excess.assign(pixels, 0.0f);
      }
      ++result.failed;
      if (shows) ++result.failed_in_support;
      result.failing[i] = 1;
    };
    if (in.nan_matches_nan && !sub.finite_at(i) && !ref.finite_at(i)) return;
    if (!sub.finite_at(i) || (sub_base && !sub_base->finite_at(i))) {
      ++result.non_finite;
      fail_here();
      result.visible_error += 1.0;
      result.excess[i] = std::nanf("");
      if (!result.first_non_finite) {
        const float nan = std::nanf("");
        PixelReport report{x, y, value_at(ref, ref_base, i, kMode), {}, nan, tolerance};
        const float* p = &sub.rgba[i * 4];
        report.actual = {p[0], p[1], p[2]};
        result.first_non_finite = report;
      }
      return;
    }
    F4 raw = load4(&sub.rgba[i * 4]);
    if constexpr (kBase) raw -= load4(&sub_base->rgba[i * 4]);
    const F4 actual4 = read4<kMode>(raw);
    const std::array<float, 3> actual{actual4[0], actual4[1], actual4[2]};
    if (has_floor && !result.submission_shows && max3(abs4(actual4)) > floor) result.submission_shows = true;
    if constexpr (kView)
      if (shows && tolerance <= 2 * floor && inside(*view, sub, i)) bias.add(reference.value(i), actual);
    // Position deviation: the pixel matches if any reference pixel within the radius does.
    // Most match the pixel itself, so it is tried first.
    float best = std::numeric_limits<float>::infinity();
    if (reference.matchable(i)) best = max3(abs4(reference.value4(i) - actual4));
    if (best > tolerance) {
      const int x0 = std::max(x - in.radius, 0), x1 = std::min(x + in.radius, ref.width - 1);
      const int y0 = std::max(y - in.radius, 0), y1 = std::min(y + in.radius, ref.height - 1);
      for (int ny = y0; ny <= y1 && best > tolerance; ++ny) {
        for (int nx = x0; nx <= x1; ++nx) {
          const std::size_t j = ref.index(nx, ny);
          if (!reference.matchable(j)) continue;
          best = std::min(best, max3(abs4(reference.value4(j) - actual4)));
          if (best <= tolerance) break;
        }
      }
    }
    if (best <= tolerance) return;
    fail_here();
    // The reference's pixel as read (where it is matchable, the same bits as the view holds).
    F4 expected_raw = load4(&ref.rgba[i * 4]);
    if constexpr (kBase) expected_raw -= load4(&ref_base->rgba[i * 4]);
    const F4 expected4 = read4<kMode>(expected_raw);
    const std::array<float, 3> expected{expected4[0], expected4[1], expected4[2]};
    if (reference.matchable(i)) {
      // For partial credit (report/score.cpp): how far off the pixel is for its size,
      // |submission - reference| / max(|reference|, floor) on its largest channel, so that a dim
      // pixel off by a little counts as much as a bright one off by as much of itself; 1 where
      // the reference has nothing to match there.
      F4 size = abs4(expected4);
      const F4 floor4{relative_floor, relative_floor, relative_floor, relative_floor};
      size = size < floor4 ? floor4 : size;
      result.relative_error += max3_from_zero(abs4(actual4 - expected4) / size);
    } else {
      result.relative_error += 1.0f;
    }
    const float excess = best - tolerance;
    // How plainly a person sees it: the largest channel difference with both clamped to [0, 1].
    result.visible_error += max3_from_zero(abs4(read4<ValueMode::display>(expected4) - read4<ValueMode::display>(actual4)));
    const float brighter = (actual[0] + actual[1] + actual[2]) - (expected[0] + expected[1] + expected[2]);
    result.excess[i] = std::copysign(best / tolerance, brighter);
    if (!result.worst || excess > result.worst_excess) {
      result.worst_excess = excess;
      result.worst = PixelReport{x, y, expected, actual, max3(abs4(expected4 - actual4)), tolerance};
    }
  };

  const std::uint8_t* ref_covered = ref.covered.data();
  const std::uint8_t* sub_covered = sub.covered.data();
  // Giving up early needs the number of pixels that will be compared, counted first.
  std::size_t give_up_at = std::numeric_limits<std::size_t>::max();
  std::size_t to_compare = 0;
  if (in.give_up_above >= 0) {
    for (std::size_t i = 0; i < pixels; ++i)
      to_compare += (ref_covered[i] & sub_covered[i] & (ignore != nullptr ? !ignore[i] : 1)) != 0;
    give_up_at = static_cast<std::size_t>(in.give_up_above * static_cast<double>(to_compare));
  }
  for (int y = 0; y < ref.height; ++y) {
    const std::size_t row = ref.index(0, y);
    for (int x = 0; x < ref.width; ++x) {
      const std::size_t i = row + static_cast<std::size_t>(x);
      // Eight pixels at once where neither render covers any (the background).
      if (x + 8 <= ref.width) {
        std::uint64_t a, b;
        std::memcpy(&a, ref_covered + i, 8);
        std::memcpy(&b, sub_covered + i, 8);
        if ((a & b) == 0) {
          x += 7;
          continue;
        }
      }
      if (!(ref_covered[i] & sub_covered[i])) continue;
      if (ignore != nullptr && ignore[i]) continue;
      ++result.compared;
      const bool matchable = reference.matchable(i);
      const F4 expected = reference.value4(i);
      const bool shows = matchable && max3(abs4(expected)) > floor;
      if (shows) ++result.support;
      const float tolerance = tolerances[i * tolerance_stride];
      // Accepted here only when certainly within tolerance: finite (an overflowing sum is sent
      // to the slow path too), matchable, every channel near enough (NaN is never near).
      F4 raw = load4(&sub.rgba[i * 4]);
      float channels = raw[0] + raw[1] + raw[2];
      if constexpr (kBase) {
        const F4 under = load4(&sub_base->rgba[i * 4]);
        channels += under[0] + under[1] + under[2];
        raw -= under;
      }
      const F4 actual = read4<kMode>(raw);
      const I4 near = abs4(expected - actual) <= F4{tolerance, tolerance, tolerance, tolerance};
      if (!(matchable && channels * 0.0f == 0.0f && (near[0] & near[1] & near[2]))) {
        slow(i, x, y, shows, tolerance);
        if (result.failed > give_up_at) {
          result.compared = to_compare;
          result.gave_up = true;
          return result;
        }
        continue;
      }
      if (has_floor) {
        if (!result.submission_shows && max3(abs4(actual)) > floor) result.submission_shows = true;
        if constexpr (kView)
          if (shows && tolerance <= 2 * floor && inside(*view, sub, i))
            bias.add({expected[0], expected[1], expected[2]}, {actual[0], actual[1], actual[2]});
      }
    }
  }
  if (result.failed > 0)
    result.largest_far_cluster = largest_far_cluster(result.excess, ref.width, ref.height);
  bias.into(result);
  return result;
}

template <ValueMode kMode>
Comparison compare_in_mode(const CompareInputs& in, bool base, const ReferenceView* view) {
  if (base) return view ? compare_pixels<kMode, true, true>(in, view) : compare_pixels<kMode, true, false>(in, nullptr);
  return view ? compare_pixels<kMode, false, true>(in, view) : compare_pixels<kMode, false, false>(in, nullptr);
}

}  // namespace

Comparison compare(const CompareInputs& in) {
  const bool base = in.reference_base != nullptr && in.submission_base != nullptr;
  // The reference is read once into a view (each pixel is a neighbour of up to (2r+1)^2 others)
  // when the caller keeps one, or when a bias is summed (it needs ReferenceView::interior);
  // otherwise straight from the images: a comparison made once (the diagnosis's) mostly reads each
  // reference pixel once, on the fast path.
  ReferenceView made;
  const ReferenceView* view = in.view;
  if (view == nullptr && in.visible_floor >= 0) {
    made = prepare_reference(*in.reference, base ? in.reference_base : nullptr, in.mode);
    view = &made;
  }
  if (in.mode == ValueMode::display) return compare_in_mode<ValueMode::display>(in, base, view);
  return compare_in_mode<ValueMode::contribution>(in, base, view);
}

namespace {

// The high bit of each of the eight bytes that is not zero.
[[gnu::always_inline]] inline std::uint64_t nonzero_bytes(std::uint64_t w) {
  constexpr std::uint64_t kLow7 = 0x7f7f7f7f7f7f7f7fULL, kHigh = 0x8080808080808080ULL;
  return (((w & kLow7) + kLow7) | w) & kHigh;
}

}  // namespace

CoverageComparison compare_coverage(const Image& reference, const Image& submission, int radius) {
  CoverageComparison result;
  const std::uint8_t* ref_covered = reference.covered.data();
  const std::uint8_t* sub_covered = submission.covered.data();
  for (int y = 0; y < reference.height; ++y) {
    for (int x = 0; x < reference.width; ++x) {
      const std::size_t i = reference.index(x, y);
      // Eight pixels at once where both cover the same of them (most of the image): only the
      // union to count.
      if (x + 8 <= reference.width) {
        std::uint64_t a, b;
        std::memcpy(&a, ref_covered + i, 8);
        std::memcpy(&b, sub_covered + i, 8);
        const std::uint64_t in_a = nonzero_bytes(a), in_b = nonzero_bytes(b);
        if (in_a == in_b) {
          result.union_covered += static_cast<std::size_t>(__builtin_popcountll(in_a));
          x += 7;
          continue;
        }
      }
      const bool r = ref_covered[i] != 0, s = sub_covered[i] != 0;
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
