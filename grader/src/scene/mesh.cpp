// Procedural meshes, and face and vertex normals (see mesh.h); OBJ files are read in obj.cpp.
//
// Numerical notes: normals are computed in double precision from the float corners, so
// neither overflow (corners up to FLT_MAX) nor underflow (tiny triangles) of the cross
// product can turn into inf or NaN, and every normal that comes out is either a unit vector
// or the zero vector / a documented fallback.
#include "scene/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

#include "grader/problem.h"

namespace grader::scene {

namespace {

using dvec3 = glm::dvec3;

constexpr double kPi = glm::pi<double>();

// Largest tessellation count accepted by the procedural shapes. Larger requests are clamped
// so the vertex count stays far below what 32-bit indices (and memory) can hold.
constexpr int kMaxTessellation = 4096;

// A triangle whose edge cross product is shorter than this fraction of |e1| * |e2| (the sine
// of its sharpest possible angle) is treated as degenerate: its normal direction would be
// rounding noise.
constexpr double kDegenerateSine = 1e-10;

// A normal (or a sum of unit face normals) shorter than this cannot be normalized reliably.
constexpr double kMinNormalLength = 1e-20;
constexpr double kMinNormalSum = 1e-6;

bool is_finite(const dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

glm::vec3 to_float(const dvec3& v) {
  return glm::vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}

// Writes the unit vector of v (in float) to out; false when v cannot be normalized.
bool normalize_double(const dvec3& v, double min_length, glm::vec3& out) {
  if (!is_finite(v)) return false;
  const double len = glm::length(v);
  if (!std::isfinite(len) || !(len > min_length)) return false;
  const glm::vec3 n = to_float(v / len);
  if (!is_finite(n)) return false;
  out = n;
  return true;
}

// (x, y, z), a unit vector in double, rounded to float and renormalized there.
glm::vec3 unit_float(double x, double y, double z) {
  glm::vec3 n = to_float(dvec3(x, y, z));
  const double len = glm::length(dvec3(n));
  if (len > 0.0) n = to_float(dvec3(n) / len);
  return n;
}

std::uint32_t u32(std::size_t i) { return static_cast<std::uint32_t>(i); }

void push_triangle(Mesh& mesh, std::size_t a, std::size_t b, std::size_t c) {
  mesh.indices.push_back(u32(a));
  mesh.indices.push_back(u32(b));
  mesh.indices.push_back(u32(c));
}

int clamp_count(int value, int minimum) { return std::clamp(value, minimum, kMaxTessellation); }

bool triangle_in_range(const Mesh& mesh, std::size_t t) {
  const std::size_t n = mesh.positions.size();
  return mesh.indices[3 * t] < n && mesh.indices[3 * t + 1] < n && mesh.indices[3 * t + 2] < n;
}

// Vertex normals from the faces, for every position (see compute_vertex_normals).
std::vector<glm::vec3> vertex_normals_from_faces(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::vector<dvec3> sum(n, dvec3(0.0));
  std::vector<glm::vec3> first(n, glm::vec3(0.0f));
  std::vector<bool> has_first(n, false);

  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!triangle_in_range(mesh, t)) continue;  // out-of-range indices: skip the triangle
    const std::uint32_t ia = mesh.indices[3 * t];
    const std::uint32_t ib = mesh.indices[3 * t + 1];
    const std::uint32_t ic = mesh.indices[3 * t + 2];
    const glm::vec3 fn = face_normal(mesh.positions[ia], mesh.positions[ib], mesh.positions[ic]);
    if (fn == glm::vec3(0.0f)) continue;  // degenerate: adds nothing
    // A non-degenerate triangle has three distinct corners, so each vertex gets it once.
    for (std::uint32_t v : {ia, ib, ic}) {
      sum[v] += dvec3(fn);
      if (!has_first[v]) {
        first[v] = fn;
        has_first[v] = true;
      }
    }
  }

  std::vector<glm::vec3> out(n);
  for (std::size_t v = 0; v < n; ++v) {
    glm::vec3 normal;
    if (normalize_double(sum[v], kMinNormalSum, normal)) {
      out[v] = normal;
    } else if (has_first[v]) {
      out[v] = first[v];
    } else {
      out[v] = glm::vec3(0.0f, 0.0f, 1.0f);
    }
  }
  return out;
}

}  // namespace

// ---- procedural shapes --------------------------------------------------------------------

namespace {

// u around the axis, v from the south pole (0) to the north (1); tangents d/dtheta.
void add_sphere_texture_frame(Mesh& mesh, int slices, int stacks) {
  const std::size_t ns = static_cast<std::size_t>(slices);
  const std::size_t rings = static_cast<std::size_t>(stacks) - 1;
  mesh.texcoords.reserve(mesh.positions.size());
  mesh.tangents.reserve(mesh.positions.size());
  mesh.texcoords.emplace_back(0.5f, 1.0f);
  mesh.tangents.emplace_back(1.0f, 0.0f, 0.0f, 1.0f);
  for (std::size_t r = 1; r <= rings; ++r) {
    for (std::size_t s = 0; s < ns; ++s) {
      const double theta = 2.0 * kPi * static_cast<double>(s) / static_cast<double>(slices);
      mesh.texcoords.emplace_back(static_cast<float>(static_cast<double>(s) / static_cast<double>(slices)),
                                  static_cast<float>(1.0 - static_cast<double>(r) / static_cast<double>(stacks)));
      // d/dtheta of the position: unit length as it is
      mesh.tangents.emplace_back(static_cast<float>(-std::sin(theta)), 0.0f, static_cast<float>(-std::cos(theta)), 1.0f);
    }
  }
  mesh.texcoords.emplace_back(0.5f, 0.0f);
  mesh.tangents.emplace_back(1.0f, 0.0f, 0.0f, 1.0f);
}

}  // namespace

// slices is clamped to [3, 4096] and stacks to [2, 4096]. One vertex at each pole (shared by
// that pole's triangle fan, so no triangle is degenerate) and `slices` vertices on each of the
// stacks - 1 inner rings: slices * (stacks - 1) + 2 vertices, 2 * slices * (stacks - 1)
// triangles.
Mesh make_sphere(int slices, int stacks) {
  slices = clamp_count(slices, 3);
  stacks = clamp_count(stacks, 2);
  const std::size_t ns = static_cast<std::size_t>(slices);
  const std::size_t rings = static_cast<std::size_t>(stacks) - 1;

  Mesh mesh;
  mesh.positions.reserve(ns * rings + 2);
  mesh.positions.emplace_back(0.0f, 1.0f, 0.0f);  // north pole, index 0
  for (std::size_t r = 1; r <= rings; ++r) {
    const double phi = kPi * static_cast<double>(r) / static_cast<double>(stacks);
    const double y = std::cos(phi);
    const double radius = std::sin(phi);
    for (std::size_t s = 0; s < ns; ++s) {
      const double theta = 2.0 * kPi * static_cast<double>(s) / static_cast<double>(slices);
      mesh.positions.push_back(unit_float(radius * std::cos(theta), y, -radius * std::sin(theta)));
    }
  }
  mesh.positions.emplace_back(0.0f, -1.0f, 0.0f);  // south pole, last
  // Texture coordinates and tangents in a function of their own, which calls no unit_float:
  // computed in the loop above with it, they made GCC stop inlining unit_float there, and
  // that changed the last bit of 200 of a sphere's 1106 positions, and so the renders.
  add_sphere_texture_frame(mesh, slices, stacks);
  mesh.normals = mesh.positions;                   // unit sphere: normal == position

  const std::size_t south = mesh.positions.size() - 1;
  auto ring_vertex = [&](std::size_t r, std::size_t s) { return 1 + (r - 1) * ns + (s % ns); };
  mesh.indices.reserve(6 * ns * rings);
  for (std::size_t s = 0; s < ns; ++s) push_triangle(mesh, 0, ring_vertex(1, s), ring_vertex(1, s + 1));
  for (std::size_t r = 1; r < rings; ++r) {
    for (std::size_t s = 0; s < ns; ++s) {
      const std::size_t a = ring_vertex(r, s);
      const std::size_t b = ring_vertex(r + 1, s);
      const std::size_t c = ring_vertex(r + 1, s + 1);
      const std::size_t d = ring_vertex(r, s + 1);
      push_triangle(mesh, a, b, c);
      push_triangle(mesh, a, c, d);
    }
  }
  for (std::size_t s = 0; s < ns; ++s) {
    push_triangle(mesh, south, ring_vertex(rings, s + 1), ring_vertex(rings, s));
  }
  return mesh;
}

Mesh make_cube() {
  struct Face {
    glm::vec3 n, u, v;  // u x v == n, so (-u-v, u-v, u+v, -u+v) runs counter-clockwise
  };
  const Face faces[6] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
  };
  const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  Mesh mesh;
  mesh.positions.reserve(24);
  mesh.normals.reserve(24);
  mesh.indices.reserve(36);
  for (const Face& f : faces) {
    const std::size_t base = mesh.positions.size();
    for (const auto& c : corners) {
      mesh.positions.push_back(f.n + c[0] * f.u + c[1] * f.v);
      mesh.normals.push_back(f.n);
      mesh.texcoords.emplace_back((c[0] + 1.0f) / 2.0f, (c[1] + 1.0f) / 2.0f);
      mesh.tangents.emplace_back(f.u, 1.0f);
    }
    push_triangle(mesh, base, base + 1, base + 2);
    push_triangle(mesh, base, base + 2, base + 3);
  }
  return mesh;
}

// divisions is clamped to [1, 4096]: (divisions + 1)^2 vertices, 2 * divisions^2 triangles.
Mesh make_plane(int divisions) {
  divisions = clamp_count(divisions, 1);
  const std::size_t n = static_cast<std::size_t>(divisions);
  Mesh mesh;
  mesh.positions.reserve((n + 1) * (n + 1));
  for (std::size_t j = 0; j <= n; ++j) {
    const double y = -1.0 + 2.0 * static_cast<double>(j) / static_cast<double>(n);
    for (std::size_t i = 0; i <= n; ++i) {
      const double x = -1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(n);
      mesh.positions.push_back(to_float(dvec3(x, y, 0.0)));
      mesh.texcoords.emplace_back(static_cast<float>((x + 1.0) / 2.0), static_cast<float>((y + 1.0) / 2.0));
    }
  }
  mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
  mesh.tangents.assign(mesh.positions.size(), glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
  auto at = [&](std::size_t i, std::size_t j) { return j * (n + 1) + i; };
  mesh.indices.reserve(6 * n * n);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < n; ++i) {
      push_triangle(mesh, at(i, j), at(i + 1, j), at(i + 1, j + 1));
      push_triangle(mesh, at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return mesh;
}

// rings and sides are clamped to [3, 4096]. minor is clamped to [1e-3, 1e6] (a non-finite
// value counts as the minimum), and major to [minor * 1.001, 2e6] so the tube never reaches
// the axis (no self-intersection, no degenerate triangles). rings * sides vertices (no seam
// duplicates), 2 * rings * sides triangles.
Mesh make_torus(float major, float minor, int rings, int sides) {
  rings = clamp_count(rings, 3);
  sides = clamp_count(sides, 3);
  double r_minor = std::isfinite(minor) ? static_cast<double>(minor) : 0.0;
  r_minor = std::clamp(r_minor, 1e-3, 1e6);
  double r_major = std::isfinite(major) ? static_cast<double>(major) : 0.0;
  r_major = std::clamp(r_major, r_minor * 1.001, 2e6);

  const std::size_t nr = static_cast<std::size_t>(rings);
  const std::size_t ns = static_cast<std::size_t>(sides);
  Mesh mesh;
  mesh.positions.reserve(nr * ns);
  mesh.normals.reserve(nr * ns);
  for (std::size_t i = 0; i < nr; ++i) {
    const double u = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(rings);
    const double cu = std::cos(u);
    const double su = -std::sin(u);
    for (std::size_t j = 0; j < ns; ++j) {
      const double v = 2.0 * kPi * static_cast<double>(j) / static_cast<double>(sides);
      const double cv = std::cos(v);
      const double sv = std::sin(v);
      const dvec3 normal(cv * cu, sv, cv * su);
      const dvec3 centre(r_major * cu, 0.0, r_major * su);
      mesh.positions.push_back(to_float(centre + r_minor * normal));
      mesh.normals.push_back(unit_float(normal.x, normal.y, normal.z));
    }
  }
  // In a loop of their own, as the sphere's (add_sphere_texture_frame).
  for (std::size_t i = 0; i < nr; ++i) {
    const double u = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(rings);
    for (std::size_t j = 0; j < ns; ++j) {
      mesh.texcoords.emplace_back(static_cast<float>(static_cast<double>(i) / static_cast<double>(rings)),
                                  static_cast<float>(static_cast<double>(j) / static_cast<double>(sides)));
      // along the ring: d/du, unit length as it is
      mesh.tangents.emplace_back(static_cast<float>(-std::sin(u)), 0.0f, static_cast<float>(-std::cos(u)), 1.0f);
    }
  }
  auto at = [&](std::size_t i, std::size_t j) { return (i % nr) * ns + (j % ns); };
  mesh.indices.reserve(6 * nr * ns);
  for (std::size_t i = 0; i < nr; ++i) {
    for (std::size_t j = 0; j < ns; ++j) {
      push_triangle(mesh, at(i, j), at(i + 1, j), at(i + 1, j + 1));
      push_triangle(mesh, at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return mesh;
}

// ---- normals ------------------------------------------------------------------------------

glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  if (!is_finite(a) || !is_finite(b) || !is_finite(c)) return glm::vec3(0.0f);
  const dvec3 e1 = dvec3(b) - dvec3(a);
  const dvec3 e2 = dvec3(c) - dvec3(a);
  const dvec3 n = glm::cross(e1, e2);
  const double len = glm::length(n);
  const double scale = glm::length(e1) * glm::length(e2);
  if (!std::isfinite(len) || !(len > 0.0) || !(len > kDegenerateSine * scale)) {
    return glm::vec3(0.0f);
  }
  glm::vec3 out;
  if (!normalize_double(n, 0.0, out)) return glm::vec3(0.0f);
  return out;
}

void compute_vertex_normals(Mesh& mesh) { mesh.normals = vertex_normals_from_faces(mesh); }

// Normals missing at the end of mesh.normals (fewer than positions) count as zero-length and
// are replaced; extra ones are dropped. A normal is normalizable when it is finite and longer
// than 1e-20.
std::size_t repair_normals(Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::size_t replaced = 0;
  std::vector<bool> bad(n, false);
  const std::size_t given = std::min(n, mesh.normals.size());
  mesh.normals.resize(n, glm::vec3(0.0f));
  for (std::size_t v = 0; v < n; ++v) {
    glm::vec3 unit;
    if (v < given && normalize_double(dvec3(mesh.normals[v]), kMinNormalLength, unit)) {
      mesh.normals[v] = unit;
    } else {
      bad[v] = true;
      ++replaced;
    }
  }
  if (replaced > 0) {
    const std::vector<glm::vec3> computed = vertex_normals_from_faces(mesh);
    for (std::size_t v = 0; v < n; ++v) {
      if (bad[v]) mesh.normals[v] = computed[v];
    }
  }
  return replaced;
}

}  // namespace grader::scene
