// Meshes the scenes are built from: procedural shapes and OBJ files, with normals as the
// lecture defines them. Pure CPU code; no GL here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "grader/problem.h"

namespace grader::scene {

// An indexed triangle mesh. normals has one entry per position, each of unit length.
struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<std::uint32_t> indices;  // three per triangle

  std::size_t triangle_count() const { return indices.size() / 3; }
};

// Unit sphere centred at the origin, `slices` around the Y axis (>= 3) and `stacks` from pole
// to pole (>= 2). Normals are the exact surface normals.
Mesh make_sphere(int slices, int stacks);
// Cube with side 2 centred at the origin; each face has its own four vertices carrying the
// face normal (24 vertices, 12 triangles).
Mesh make_cube();
// Square [-1,1] x [-1,1] in the XY plane facing +Z, split into `divisions` x `divisions`
// quads (>= 1), so per-vertex lighting has vertices to work with.
Mesh make_plane(int divisions);
// Torus around the Y axis: `major` radius of the ring, `minor` radius of the tube, `rings`
// segments around Y (>= 3) and `sides` around the tube (>= 3). Exact normals.
Mesh make_torus(float major, float minor, int rings, int sides);

// Unit normal of triangle (a, b, c) by the cross product of two edges, counter-clockwise
// front. A degenerate triangle (zero area, or non-finite corners) gives the zero vector.
glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// Replaces mesh.normals with vertex normals: the normalized sum of the face normals of the
// triangles around each vertex. Degenerate triangles add nothing. A vertex whose sum is zero
// (only degenerate triangles around it, or faces that cancel) takes the normal of its first
// non-degenerate adjacent face, and (0, 0, 1) when it has none. Never produces NaN.
void compute_vertex_normals(Mesh& mesh);

// Normalizes every normal in place; a zero-length or non-finite normal is replaced by the
// vertex normal computed from the faces (as compute_vertex_normals). Returns how many were
// replaced.
std::size_t repair_normals(Mesh& mesh);

// Loads a triangulated OBJ file with tinyobjloader. Faces with more than three corners are
// triangulated. When the file has no normals, vertex normals are computed; bad normals in the
// file are repaired. Errors name the file (and the line where the loader says).
Result<Mesh> load_obj(const std::string& path);
// The same for OBJ text already read; `path` names it in errors.
Result<Mesh> parse_obj(const std::string& text, const std::string& path);

}  // namespace grader::scene

#include "spec/task.h"

namespace grader::scene {

// The mesh a scene describes: a procedural shape or an OBJ file.
Result<Mesh> build_mesh(const spec::MeshSpec& mesh);

}  // namespace grader::scene
