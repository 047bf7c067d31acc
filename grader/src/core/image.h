// A float RGBA image as rendered, plus which pixels the object covers. Plain data shared by
// the engine (which fills it) and the judge (which reads it); row 0 is the top row.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace grader {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;            // 4 floats per pixel, row-major from the top
  std::vector<std::uint8_t> covered;  // 1 where the object was drawn

  Image() = default;
  Image(int w, int h)
      : width(w),
        height(h),
        rgba(static_cast<std::size_t>(w) * h * 4, 0.0f),
        covered(static_cast<std::size_t>(w) * h, 0) {}

  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
  std::array<float, 3> rgb(int x, int y) const {
    const float* p = &rgba[index(x, y) * 4];
    return {p[0], p[1], p[2]};
  }
  float channel(int x, int y, int c) const { return rgba[index(x, y) * 4 + c]; }
  bool is_covered(int x, int y) const { return covered[index(x, y)] != 0; }
  std::size_t pixel_count() const { return covered.size(); }
  // Whether the pixel's red, green and blue are all finite (neither NaN nor Inf).
  bool finite_at(std::size_t pixel) const {
    const float* p = &rgba[pixel * 4];
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
  }
  // Whether a covered pixel holds NaN or Inf: first one walk over every value in order, four at a
  // time (a value times 0 is 0 only when it is finite), then, only where that walk saw one (it may
  // be in an alpha, or off the object), the exact test pixel by pixel.
  bool any_non_finite_covered() const {
    using F4 = float __attribute__((vector_size(16)));
    using I4 = std::int32_t __attribute__((vector_size(16)));
    I4 finite = {-1, -1, -1, -1};
    for (std::size_t i = 0; i + 4 <= rgba.size(); i += 4) {
      F4 v;
      std::memcpy(&v, &rgba[i], sizeof v);
      finite &= v * 0.0f == F4{};
    }
    const bool doubt = !(finite[0] & finite[1] & finite[2] & finite[3]);
    if (!doubt) return false;
    for (std::size_t i = 0; i < covered.size(); ++i)
      if (covered[i] && !finite_at(i)) return true;
    return false;  // only in an alpha or off the object
  }
  // Whether the object covers any pixel.
  bool any_covered() const {
    return std::find(covered.begin(), covered.end(), std::uint8_t{1}) != covered.end();
  }
  // Takes another render of the same size away, channel by channel (NaN stays NaN); a pixel stays
  // covered where both cover it. What one term adds to a render that holds another as well.
  void subtract(const Image& other) {
    if (other.pixel_count() != pixel_count()) return;
    for (std::size_t i = 0; i < covered.size(); ++i) {
      for (std::size_t c = 0; c < 3; ++c) rgba[i * 4 + c] -= other.rgba[i * 4 + c];
      covered[i] = covered[i] && other.covered[i] ? 1 : 0;
    }
  }
  // Adds another render of the same size, channel by channel; a pixel covered by either stays so.
  void add(const Image& other) {
    if (other.pixel_count() != pixel_count()) return;
    for (std::size_t i = 0; i < covered.size(); ++i) {
      for (std::size_t c = 0; c < 3; ++c) rgba[i * 4 + c] += other.rgba[i * 4 + c];
      covered[i] = covered[i] || other.covered[i] ? 1 : 0;
    }
  }
};

}  // namespace grader
