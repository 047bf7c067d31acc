// Tests for scene/mesh: procedural shapes, face and vertex normals, OBJ loading.
#include "scene/mesh.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "grader/problem.h"

namespace grader::scene {
namespace {

constexpr float kTol = 1e-5f;

std::string mesh_path(const std::string& name) {
  return std::string(GRADER_SOURCE_DIR) + "/tests/data/meshes/" + name;
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void expect_near_vec(const glm::vec3& actual, const glm::vec3& expected, float tol = kTol) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.z, expected.z, tol);
}

void expect_unit_normals(const Mesh& mesh) {
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
    ASSERT_TRUE(finite(mesh.normals[i])) << "normal " << i;
    EXPECT_NEAR(glm::length(mesh.normals[i]), 1.0f, kTol) << "normal " << i;
  }
}

// Indices valid, positions finite, normals unit, and every triangle non-degenerate and (when
// normals_agree: not for smoothed normals at sharp corners) wound counter-clockwise
// consistently with its vertex normals.
void expect_well_formed(const Mesh& mesh, bool normals_agree = true) {
  ASSERT_FALSE(mesh.indices.empty());
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  for (const glm::vec3& p : mesh.positions) ASSERT_TRUE(finite(p));
  expect_unit_normals(mesh);
  for (std::uint32_t i : mesh.indices) ASSERT_LT(i, mesh.positions.size());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1], c = mesh.indices[3 * t + 2];
    const glm::vec3 fn = face_normal(mesh.positions[a], mesh.positions[b], mesh.positions[c]);
    ASSERT_NEAR(glm::length(fn), 1.0f, kTol) << "triangle " << t << " is degenerate";
    if (!normals_agree) continue;
    for (std::uint32_t v : {a, b, c}) {
      EXPECT_GT(glm::dot(fn, mesh.normals[v]), 0.0f) << "triangle " << t << " vertex " << v;
    }
  }
}

// Every face normal points away from `centre` (for shapes that are star-shaped around it).
void expect_faces_point_away_from(const Mesh& mesh, const glm::vec3& centre) {
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const glm::vec3 a = mesh.positions[mesh.indices[3 * t]];
    const glm::vec3 b = mesh.positions[mesh.indices[3 * t + 1]];
    const glm::vec3 c = mesh.positions[mesh.indices[3 * t + 2]];
    const glm::vec3 centroid = (a + b + c) / 3.0f;
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), centroid - centre), 0.0f) << "triangle " << t;
  }
}

void expect_faces_point_away_from_origin(const Mesh& mesh) {
  expect_faces_point_away_from(mesh, glm::vec3(0.0f));
}

// ---- sphere -------------------------------------------------------------------------------

TEST(MeshSphere, CountsAndShape) {
  const Mesh m = make_sphere(8, 4);
  EXPECT_EQ(m.positions.size(), 8u * 3u + 2u);
  EXPECT_EQ(m.triangle_count(), 2u * 8u * 3u);
  expect_well_formed(m);
  expect_faces_point_away_from_origin(m);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(m.positions[i]), 1.0f, kTol);
    expect_near_vec(m.normals[i], m.positions[i]);  // exact surface normal
  }
}

TEST(MeshSphere, PolesHaveExactNormals) {
  const Mesh m = make_sphere(16, 9);
  int north = 0, south = 0;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    if (m.positions[i].y == 1.0f) {
      ++north;
      EXPECT_EQ(m.normals[i], glm::vec3(0.0f, 1.0f, 0.0f));
    }
    if (m.positions[i].y == -1.0f) {
      ++south;
      EXPECT_EQ(m.normals[i], glm::vec3(0.0f, -1.0f, 0.0f));
    }
  }
  EXPECT_GE(north, 1);
  EXPECT_GE(south, 1);
  expect_well_formed(m);
}

TEST(MeshSphere, MinimumAndClampedParameters) {
  const Mesh minimal = make_sphere(3, 2);
  EXPECT_EQ(minimal.positions.size(), 5u);
  EXPECT_EQ(minimal.triangle_count(), 6u);
  expect_well_formed(minimal);
  expect_faces_point_away_from_origin(minimal);

  const Mesh clamped = make_sphere(-5, 0);
  EXPECT_EQ(clamped.positions.size(), minimal.positions.size());
  EXPECT_EQ(clamped.indices, minimal.indices);
}

TEST(MeshSphere, VertexNormalsFromFacesPointOutwards) {
  Mesh m = make_sphere(12, 6);
  compute_vertex_normals(m);
  expect_unit_normals(m);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_GT(glm::dot(m.normals[i], m.positions[i]), 0.9f);
  }
}

// ---- cube ---------------------------------------------------------------------------------

TEST(MeshCube, CountsAndAxisAlignedNormals) {
  const Mesh m = make_cube();
  EXPECT_EQ(m.positions.size(), 24u);
  EXPECT_EQ(m.triangle_count(), 12u);
  expect_well_formed(m);
  expect_faces_point_away_from_origin(m);
  int per_axis_sign[3][2] = {};
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 n = m.normals[i];
    int nonzero = 0;
    for (int k = 0; k < 3; ++k) {
      if (n[k] == 0.0f) continue;
      ++nonzero;
      EXPECT_EQ(std::abs(n[k]), 1.0f);
      ++per_axis_sign[k][n[k] > 0.0f ? 1 : 0];
    }
    EXPECT_EQ(nonzero, 1) << "normal " << i << " is not axis-aligned";
    // The vertex lies on the face its normal names, and on the cube of side 2.
    EXPECT_FLOAT_EQ(glm::dot(m.positions[i], n), 1.0f);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(std::abs(m.positions[i][k]), 1.0f);
  }
  for (auto& axis : per_axis_sign) {
    EXPECT_EQ(axis[0], 4);
    EXPECT_EQ(axis[1], 4);
  }
}

TEST(MeshCube, FaceNormalsMatchVertexNormalsExactly) {
  const Mesh m = make_cube();
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
    const glm::vec3 fn = face_normal(m.positions[a], m.positions[b], m.positions[c]);
    expect_near_vec(fn, m.normals[a]);
    EXPECT_EQ(m.normals[a], m.normals[b]);
    EXPECT_EQ(m.normals[a], m.normals[c]);
  }
}

// ---- plane --------------------------------------------------------------------------------

TEST(MeshPlane, CountsBoundsAndFacing) {
  const Mesh m = make_plane(4);
  EXPECT_EQ(m.positions.size(), 25u);
  EXPECT_EQ(m.triangle_count(), 32u);
  expect_well_formed(m);
  glm::vec3 lo(10.0f), hi(-10.0f);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_EQ(m.positions[i].z, 0.0f);
    EXPECT_EQ(m.normals[i], glm::vec3(0.0f, 0.0f, 1.0f));
    lo = glm::min(lo, m.positions[i]);
    hi = glm::max(hi, m.positions[i]);
  }
  EXPECT_EQ(lo, glm::vec3(-1.0f, -1.0f, 0.0f));
  EXPECT_EQ(hi, glm::vec3(1.0f, 1.0f, 0.0f));
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::vec3 fn = face_normal(m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]],
                                     m.positions[m.indices[3 * t + 2]]);
    expect_near_vec(fn, glm::vec3(0.0f, 0.0f, 1.0f));
  }
}

TEST(MeshPlane, ClampsDivisions) {
  const Mesh m = make_plane(0);
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangle_count(), 2u);
  expect_well_formed(m);
  EXPECT_EQ(make_plane(-3).indices, m.indices);
}

// ---- torus --------------------------------------------------------------------------------

TEST(MeshTorus, CountsAndExactNormals) {
  const float major = 1.0f, minor = 0.25f;
  const Mesh m = make_torus(major, minor, 24, 12);
  EXPECT_EQ(m.positions.size(), 24u * 12u);
  EXPECT_EQ(m.triangle_count(), 2u * 24u * 12u);
  expect_well_formed(m);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 p = m.positions[i];
    // Centre of the tube circle this vertex lies on.
    const glm::vec3 c = major * glm::normalize(glm::vec3(p.x, 0.0f, p.z));
    EXPECT_NEAR(glm::length(p - c), minor, kTol);
    expect_near_vec(m.normals[i], (p - c) / minor, 1e-4f);
  }
  // Faces point out of the tube.
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::vec3 a = m.positions[m.indices[3 * t]];
    const glm::vec3 b = m.positions[m.indices[3 * t + 1]];
    const glm::vec3 cc = m.positions[m.indices[3 * t + 2]];
    const glm::vec3 centroid = (a + b + cc) / 3.0f;
    const glm::vec3 tube = major * glm::normalize(glm::vec3(centroid.x, 0.0f, centroid.z));
    EXPECT_GT(glm::dot(glm::cross(b - a, cc - a), centroid - tube), 0.0f) << "triangle " << t;
  }
}

TEST(MeshTorus, InvalidParametersAreClamped) {
  for (const Mesh& m :
       {make_torus(0.0f, 0.0f, 0, 0), make_torus(-1.0f, 2.0f, 3, 3),
        make_torus(std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 2, 1)}) {
    EXPECT_EQ(m.positions.size(), 9u);
    EXPECT_EQ(m.triangle_count(), 18u);
    expect_well_formed(m);
  }
}

// ---- face_normal --------------------------------------------------------------------------

TEST(MeshFaceNormal, CounterClockwiseIsFront) {
  expect_near_vec(face_normal({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), {0, 0, 1});
  expect_near_vec(face_normal({0, 0, 0}, {0, 1, 0}, {1, 0, 0}), {0, 0, -1});
  expect_near_vec(face_normal({0, 0, 0}, {0, 0, 3}, {7, 0, 0}), {0, 1, 0});
}

TEST(MeshFaceNormal, DegenerateTrianglesGiveZero) {
  const glm::vec3 zero(0.0f);
  EXPECT_EQ(face_normal({1, 2, 3}, {1, 2, 3}, {1, 2, 3}), zero);       // a point
  EXPECT_EQ(face_normal({0, 0, 0}, {0, 0, 0}, {0, 1, 0}), zero);       // repeated corner
  EXPECT_EQ(face_normal({0, 0, 0}, {1, 1, 1}, {2, 2, 2}), zero);       // collinear
  EXPECT_EQ(face_normal({0, 0, 0}, {1, 0, 0}, {2, 1e-13f, 0}), zero);  // almost collinear
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(face_normal({nan, 0, 0}, {1, 0, 0}, {0, 1, 0}), zero);
  EXPECT_EQ(face_normal({0, 0, 0}, {inf, 0, 0}, {0, 1, 0}), zero);
  EXPECT_EQ(face_normal({0, 0, 0}, {1, 0, 0}, {0, -inf, 0}), zero);
}

TEST(MeshFaceNormal, TinyAndHugeTrianglesStayUnit) {
  // Computed without overflow or underflow.
  expect_near_vec(face_normal({0, 0, 0}, {1e-20f, 0, 0}, {0, 1e-20f, 0}), {0, 0, 1});
  expect_near_vec(face_normal({-3e38f, 0, 0}, {3e38f, 0, 0}, {0, 3e38f, 0}), {0, 0, 1});
}

// ---- vertex normals -----------------------------------------------------------------------

// The corner of a tetrahedron at the origin with three faces around it (and the slanted one).
Mesh tetrahedron() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

TEST(MeshVertexNormals, NormalizedSumOfAdjacentFaceNormals) {
  Mesh m = tetrahedron();
  compute_vertex_normals(m);
  ASSERT_EQ(m.normals.size(), 4u);
  const glm::vec3 slanted = glm::normalize(glm::vec3(1, 1, 1));
  expect_near_vec(m.normals[0], -glm::normalize(glm::vec3(1, 1, 1)));
  expect_near_vec(m.normals[1], glm::normalize(glm::vec3(0, 0, -1) + glm::vec3(0, -1, 0) + slanted));
  expect_near_vec(m.normals[2], glm::normalize(glm::vec3(0, 0, -1) + glm::vec3(-1, 0, 0) + slanted));
  expect_near_vec(m.normals[3], glm::normalize(glm::vec3(0, -1, 0) + glm::vec3(-1, 0, 0) + slanted));
  expect_well_formed(m, /*normals_agree=*/false);
}

TEST(MeshVertexNormals, DegenerateTrianglesAddNothing) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}, {2, 0, 0}};
  // A good triangle facing +Z, a zero-area triangle touching vertex 0 and 1, and one made of
  // the same vertex three times.
  m.indices = {0, 1, 2, 0, 1, 4, 3, 3, 3};
  compute_vertex_normals(m);
  ASSERT_EQ(m.normals.size(), 5u);
  for (const glm::vec3& n : m.normals) {
    ASSERT_TRUE(finite(n));
    EXPECT_NEAR(glm::length(n), 1.0f, kTol);
  }
  expect_near_vec(m.normals[0], {0, 0, 1});
  expect_near_vec(m.normals[1], {0, 0, 1});
  expect_near_vec(m.normals[2], {0, 0, 1});
  EXPECT_EQ(m.normals[3], glm::vec3(0, 0, 1));  // only degenerate faces: the fallback
  EXPECT_EQ(m.normals[4], glm::vec3(0, 0, 1));
}

TEST(MeshVertexNormals, OnlyDegenerateTrianglesAndNonFinitePositions) {
  Mesh m;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  m.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {nan, 0, 0}};
  m.indices = {0, 1, 2, 0, 3, 1};
  compute_vertex_normals(m);
  ASSERT_EQ(m.normals.size(), 4u);
  for (const glm::vec3& n : m.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
}

TEST(MeshVertexNormals, CancellingFacesTakeTheFirstFace) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2, 0, 2, 1};  // front and back of the same triangle
  compute_vertex_normals(m);
  ASSERT_EQ(m.normals.size(), 3u);
  for (const glm::vec3& n : m.normals) expect_near_vec(n, {0, 0, 1});
}

TEST(MeshVertexNormals, EmptyMeshAndOutOfRangeIndices) {
  Mesh empty;
  compute_vertex_normals(empty);
  EXPECT_TRUE(empty.normals.empty());
  EXPECT_EQ(repair_normals(empty), 0u);

  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2, 0, 1, 99, 7, 8};  // a triangle with a bad index, and a partial one
  compute_vertex_normals(m);
  ASSERT_EQ(m.normals.size(), 3u);
  for (const glm::vec3& n : m.normals) expect_near_vec(n, {0, 0, 1});
}

TEST(MeshRepairNormals, ReplacesOnlyBadNormals) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {9, 9, 9}};
  m.indices = {0, 1, 2, 0, 2, 3, 4, 4, 4};  // a quad facing +Z and a degenerate triangle
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  m.normals = {{0, 3, 4}, {0, 0, 0}, {nan, 0, 1}, {inf, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(repair_normals(m), 4u);
  ASSERT_EQ(m.normals.size(), 5u);
  expect_unit_normals(m);
  expect_near_vec(m.normals[0], {0, 0.6f, 0.8f});  // kept, normalized
  expect_near_vec(m.normals[1], {0, 0, 1});        // from the faces
  expect_near_vec(m.normals[2], {0, 0, 1});
  expect_near_vec(m.normals[3], {0, 0, 1});
  EXPECT_EQ(m.normals[4], glm::vec3(0, 0, 1));  // no usable face: the fallback

  EXPECT_EQ(repair_normals(m), 0u);  // now all good
}

TEST(MeshRepairNormals, MissingNormalsCountAsBad) {
  Mesh m = tetrahedron();
  m.normals = {{-1, -1, -1}};
  EXPECT_EQ(repair_normals(m), 3u);
  ASSERT_EQ(m.normals.size(), 4u);
  expect_well_formed(m, /*normals_agree=*/false);
  expect_faces_point_away_from(m, glm::vec3(0.25f));
  expect_near_vec(m.normals[0], -glm::normalize(glm::vec3(1, 1, 1)));  // kept, normalized
  Mesh computed = tetrahedron();
  compute_vertex_normals(computed);
  for (std::size_t i = 1; i < 4; ++i) expect_near_vec(m.normals[i], computed.normals[i]);
}

// ---- OBJ ----------------------------------------------------------------------------------

TEST(MeshObj, LoadsWithoutNormals) {
  const auto mesh = load_obj(mesh_path("tetra_no_normals.obj"));
  ASSERT_TRUE(mesh.has_value()) << format_problem(mesh.error());
  EXPECT_EQ(mesh->positions.size(), 4u);
  EXPECT_EQ(mesh->triangle_count(), 4u);
  expect_well_formed(*mesh, /*normals_agree=*/false);
  expect_faces_point_away_from(*mesh, glm::vec3(0.25f));
  Mesh expected = tetrahedron();
  compute_vertex_normals(expected);
  // Vertices come in the order the faces first use them: match them by position.
  for (std::size_t i = 0; i < 4; ++i) {
    std::size_t found = 0;
    for (std::size_t j = 0; j < 4; ++j) {
      if (mesh->positions[j] != expected.positions[i]) continue;
      ++found;
      expect_near_vec(mesh->normals[j], expected.normals[i]);
    }
    EXPECT_EQ(found, 1u) << "position " << i;
  }
}

TEST(MeshObj, LoadsPerCornerNormals) {
  const auto mesh = load_obj(mesh_path("cube_normals.obj"));
  ASSERT_TRUE(mesh.has_value()) << format_problem(mesh.error());
  // 8 positions x 3 normals each: one vertex per (position, normal) pair.
  EXPECT_EQ(mesh->positions.size(), 24u);
  EXPECT_EQ(mesh->triangle_count(), 12u);
  expect_well_formed(*mesh);
  expect_faces_point_away_from_origin(*mesh);
  for (std::size_t t = 0; t < mesh->triangle_count(); ++t) {
    const std::uint32_t a = mesh->indices[3 * t];
    const glm::vec3 fn = face_normal(mesh->positions[a], mesh->positions[mesh->indices[3 * t + 1]],
                                     mesh->positions[mesh->indices[3 * t + 2]]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(mesh->normals[mesh->indices[3 * t + k]], fn);
  }
}

// Every procedural shape has texture coordinates in [0, 1] and unit tangents perpendicular to
// its normals, one per vertex; the course framework feeds them (aTexCoord).
TEST(MeshShapes, HaveTextureCoordinatesAndTangents) {
  for (const Mesh& mesh : {make_sphere(16, 8), make_cube(), make_plane(4), make_torus(1.0f, 0.25f, 12, 8)}) {
    ASSERT_EQ(mesh.texcoords.size(), mesh.positions.size());
    ASSERT_EQ(mesh.tangents.size(), mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      EXPECT_GE(mesh.texcoords[i].x, 0.0f);
      EXPECT_LE(mesh.texcoords[i].x, 1.0f);
      EXPECT_GE(mesh.texcoords[i].y, 0.0f);
      EXPECT_LE(mesh.texcoords[i].y, 1.0f);
      const glm::vec3 t(mesh.tangents[i]);
      EXPECT_NEAR(glm::length(t), 1.0f, 1e-5f);
      EXPECT_FLOAT_EQ(mesh.tangents[i].w, 1.0f);
      if (std::abs(mesh.normals[i].y) < 0.999f) {  // not at a pole, where the sphere has no u
        EXPECT_NEAR(glm::dot(t, mesh.normals[i]), 0.0f, 1e-5f) << i;
      }
    }
  }
  // The plane's corners are the corners of [0, 1]^2; the sphere's v runs from south to north.
  const Mesh plane = make_plane(1);
  EXPECT_EQ(plane.texcoords.front(), glm::vec2(0.0f, 0.0f));
  EXPECT_EQ(plane.texcoords.back(), glm::vec2(1.0f, 1.0f));
  const Mesh sphere = make_sphere(8, 4);
  EXPECT_EQ(sphere.texcoords.front(), glm::vec2(0.5f, 1.0f));
  EXPECT_EQ(sphere.texcoords.back(), glm::vec2(0.5f, 0.0f));
}

TEST(MeshObj, KeepsTextureCoordinatesWhereTheFileHasThem) {
  const std::string square =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
      "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";
  const auto mesh = parse_obj(square, "square.obj");
  ASSERT_TRUE(mesh.has_value()) << format_problem(mesh.error());
  ASSERT_EQ(mesh->texcoords.size(), mesh->positions.size());
  for (std::size_t i = 0; i < mesh->positions.size(); ++i)
    EXPECT_EQ(mesh->texcoords[i], glm::vec2(mesh->positions[i]));  // vt k is v k's x and y here
  EXPECT_TRUE(mesh->tangents.empty());
  // One position with two texture coordinates is two vertices.
  const auto seam = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\n"
                              "f 1/1 2/2 3/3\nf 1/4 3/3 2/2\n",
                              "seam.obj");
  ASSERT_TRUE(seam.has_value()) << format_problem(seam.error());
  EXPECT_EQ(seam->positions.size(), 4u);
  // None in the file: none in the mesh; one that does not exist: refused.
  const auto none = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "none.obj");
  ASSERT_TRUE(none.has_value());
  EXPECT_TRUE(none->texcoords.empty());
  const auto bad = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", "bad.obj");
  ASSERT_FALSE(bad.has_value());
}

TEST(MeshObj, RepairsBadNormalsAndFlattensShapes) {
  const auto mesh = load_obj(mesh_path("quad_bad_normals.obj"));
  ASSERT_TRUE(mesh.has_value()) << format_problem(mesh.error());
  EXPECT_EQ(mesh->triangle_count(), 3u);  // the quad's two and the triangle
  EXPECT_EQ(mesh->positions.size(), 7u);
  expect_well_formed(*mesh);
  for (const glm::vec3& n : mesh->normals) expect_near_vec(n, {0, 0, 1});
  int at_z2 = 0;
  for (const glm::vec3& p : mesh->positions) at_z2 += p.z == 2.0f ? 1 : 0;
  EXPECT_EQ(at_z2, 3);  // relative indices picked the second shape's vertices
}

TEST(MeshObj, TriangulatesPolygons) {
  const auto mesh = load_obj(mesh_path("pentagon.obj"));
  ASSERT_TRUE(mesh.has_value()) << format_problem(mesh.error());
  EXPECT_EQ(mesh->triangle_count(), 3u);
  EXPECT_EQ(mesh->positions.size(), 5u);
  expect_well_formed(*mesh);
  for (const glm::vec3& n : mesh->normals) expect_near_vec(n, {0, 0, 1});
}

TEST(MeshObj, MissingFile) {
  const std::string path = mesh_path("does_not_exist.obj");
  const auto mesh = load_obj(path);
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(mesh.error().where.file, path);
  EXPECT_NE(mesh.error().message.find("does not exist"), std::string::npos) << mesh.error().message;
}

TEST(MeshObj, DirectoryIsNotAMesh) {
  const std::string path = mesh_path("");
  const auto mesh = load_obj(path);
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(mesh.error().where.file, path);
}

TEST(MeshObj, FaceIndexOutOfRangeNamesFileAndLine) {
  const std::string path = mesh_path("bad_index.obj");
  const auto mesh = load_obj(path);
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(mesh.error().where.file, path);
  EXPECT_EQ(mesh.error().where.line, 6);
  EXPECT_NE(mesh.error().message.find("vertex 9"), std::string::npos) << mesh.error().message;
  const std::string formatted = format_problem(mesh.error());
  EXPECT_EQ(formatted.rfind(path + ":6: ", 0), 0u) << formatted;
}

TEST(MeshObj, NormalIndexOutOfRange) {
  const auto mesh = load_obj(mesh_path("bad_normal_index.obj"));
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(mesh.error().where.line, 5);
  EXPECT_NE(mesh.error().message.find("normal 2"), std::string::npos) << mesh.error().message;
}

TEST(MeshObj, ZeroIndex) {
  const auto mesh = load_obj(mesh_path("zero_index.obj"));
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(mesh.error().where.line, 4);
  EXPECT_NE(mesh.error().message.find("index 0"), std::string::npos) << mesh.error().message;
}

TEST(MeshObj, NonFiniteCoordinates) {
  for (const char* name : {"nan_vertex.obj", "huge_vertex.obj"}) {
    const std::string path = mesh_path(name);
    const auto mesh = load_obj(path);
    ASSERT_FALSE(mesh.has_value()) << name;
    EXPECT_EQ(mesh.error().where.file, path);
    EXPECT_NE(mesh.error().message.find("not a finite number"), std::string::npos) << mesh.error().message;
  }
  EXPECT_EQ(load_obj(mesh_path("nan_vertex.obj")).error().where.line, 3);
  EXPECT_EQ(load_obj(mesh_path("huge_vertex.obj")).error().where.line, 2);
}

TEST(MeshObj, NoTriangles) {
  const std::string path = mesh_path("no_faces.obj");
  const auto mesh = load_obj(path);
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(mesh.error().where.file, path);
  EXPECT_EQ(mesh.error().message, "the mesh file has no triangles");
}

// Meshes that load but that the grader cannot render within float range, or that would draw
// nothing: refused at their line, with what is wrong.
TEST(MeshObj, CoordinatesBeyondWhatTheGraderRendersAreRefusedAtTheirLine) {
  const auto mesh = load_obj(mesh_path("far_vertex.obj"));
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(mesh.error().where.line, 2);
  EXPECT_NE(mesh.error().message.find("between -1e6 and 1e6"), std::string::npos) << mesh.error().message;
}

TEST(MeshObj, AFaceOfTooManyCornersIsRefusedAtItsLine) {
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  for (int i = 0; i < 300; ++i) text += " " + std::to_string(1 + i % 3);
  const auto mesh = parse_obj(text + "\n", "many.obj");
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(mesh.error().where.line, 4);
  EXPECT_NE(mesh.error().message.find("300 corners"), std::string::npos) << mesh.error().message;
}

TEST(MeshObj, AMeshOfOnlyZeroAreaTrianglesIsRefused) {
  const auto mesh = load_obj(mesh_path("zero_area.obj"));
  ASSERT_FALSE(mesh.has_value());
  EXPECT_NE(mesh.error().message.find("zero area"), std::string::npos) << mesh.error().message;
}

// Not a file: refused at once (a FIFO would block a read for ever, /dev/zero never ends), each
// saying what it is rather than "does not exist".
TEST(MeshObj, WhatIsNotARegularFileIsRefusedAtOnceSayingWhatItIs) {
  const auto zero = load_obj("/dev/zero");
  ASSERT_FALSE(zero.has_value());
  EXPECT_NE(zero.error().message.find("character device"), std::string::npos) << zero.error().message;
  const auto folder = load_obj(std::string(GRADER_SOURCE_DIR) + "/tests/data/meshes");
  ASSERT_FALSE(folder.has_value());
  EXPECT_NE(folder.error().message.find("is a folder"), std::string::npos) << folder.error().message;
  const std::string fifo = ::testing::TempDir() + "/mesh-fifo-" + std::to_string(::getpid()) + ".obj";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto pipe = load_obj(fifo);  // must not wait for a writer
  ::unlink(fifo.c_str());
  ASSERT_FALSE(pipe.has_value());
  EXPECT_NE(pipe.error().message.find("named pipe"), std::string::npos) << pipe.error().message;
}

TEST(MeshObj, LoaderErrorKeepsItsLine) {
  const std::string path = mesh_path("loader_error.obj");
  const auto mesh = load_obj(path);
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(mesh.error().where.file, path);
  EXPECT_EQ(mesh.error().where.line, 5);
  EXPECT_FALSE(mesh.error().message.empty());
}

TEST(MeshObj, AMaterialLibraryIsNeverOpened) {
  // tinyobjloader reads the text from memory and its materials from an empty text: an `mtllib`
  // line names a file that is not looked for (scene/obj.cpp).
  const auto mesh =
      parse_obj("mtllib /no/such/folder/materials.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
                "material.obj");
  ASSERT_TRUE(mesh.has_value()) << format_problem(mesh.error());
  EXPECT_EQ(mesh->triangle_count(), 1u);
}

TEST(MeshObj, ABareKeyIsCaughtByTheBuildersGuard) {
  // The one line the pass over the text and tinyobjloader take differently (scene/obj.cpp): a
  // "vt" with nothing after it counts for the pass, not for tinyobjloader, so a face that uses
  // it is refused when the mesh is built, naming the file only.
  const auto mesh = parse_obj("vt\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", "bare.obj");
  ASSERT_FALSE(mesh.has_value());
  EXPECT_EQ(format_problem(mesh.error()),
            "bare.obj: a face refers to a texture coordinate that does not exist");
}

}  // namespace
}  // namespace grader::scene

namespace grader::scene {
namespace {

// mesh.offset moves every position by it, in object space: the normals, texture coordinates,
// tangents and triangles stay as the shape has them.
TEST(MeshBuild, AnOffsetMovesEveryPositionAndNothingElse) {
  const glm::vec3 offset(1.5f, -2.0f, 30.0f);
  for (const char* shape : {"sphere", "cube", "plane", "torus", "obj"}) {
    SCOPED_TRACE(shape);
    spec::MeshSpec spec;
    spec.shape = shape;
    spec.file = mesh_path("cube_normals.obj");
    const Result<Mesh> plain = build_mesh(spec);
    ASSERT_TRUE(plain.has_value()) << format_problem(plain.error());
    spec.offset = offset;
    const Result<Mesh> moved = build_mesh(spec);
    ASSERT_TRUE(moved.has_value()) << format_problem(moved.error());
    ASSERT_EQ(moved->positions.size(), plain->positions.size());
    ASSERT_FALSE(moved->positions.empty());
    for (std::size_t i = 0; i < moved->positions.size(); ++i)
      EXPECT_EQ(moved->positions[i], plain->positions[i] + offset) << "vertex " << i;
    EXPECT_EQ(moved->normals, plain->normals);
    EXPECT_EQ(moved->indices, plain->indices);
    EXPECT_EQ(moved->texcoords, plain->texcoords);
    EXPECT_EQ(moved->tangents, plain->tangents);
  }
}

}  // namespace
}  // namespace grader::scene
