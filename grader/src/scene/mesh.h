// Meshes the scenes are built from: procedural shapes and OBJ files, with normals as the
// lecture defines them. Pure CPU code; no GL here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "grader/problem.h"

namespace grader::scene {

// An indexed triangle mesh. normals has one entry per position, each of unit length.
struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<std::uint32_t> indices;  // three per triangle
  // Texture coordinates in [0, 1], one per position, or none (an OBJ file without `vt`): a
  // shader that reads them then gets (0, 0), GL's value of an attribute that is not fed.
  std::vector<glm::vec2> texcoords;
  // Unit tangents along the texture's u, w = +1 (the handedness), one per position, where the
  // shape has them (the procedural ones); none for OBJ files.
  std::vector<glm::vec4> tangents;

  std::size_t triangle_count() const { return indices.size() / 3; }
};

// Unit sphere centred at the origin, `slices` around the Y axis (>= 3) and `stacks` from pole
// to pole (>= 2). Normals are the exact surface normals. Texture coordinates: u around the
// axis (0 to (slices - 1) / slices: the seam is not duplicated, so one column of triangles
// runs back to 0), v from 0 at the south pole to 1 at the north; tangents along u.
Mesh make_sphere(int slices, int stacks);
// Cube with side 2 centred at the origin; each face has its own four vertices carrying the
// face normal (24 vertices, 12 triangles) and the corners of [0, 1]^2 as texture coordinates.
Mesh make_cube();
// Square [-1,1] x [-1,1] in the XY plane facing +Z, split into `divisions` x `divisions`
// quads (>= 1), so per-vertex lighting has vertices to work with. Texture coordinates
// ((x + 1) / 2, (y + 1) / 2); tangent +X.
Mesh make_plane(int divisions);
// Torus around the Y axis: `major` radius of the ring, `minor` radius of the tube, `rings`
// segments around Y (>= 3) and `sides` around the tube (>= 3). Exact normals. Texture
// coordinates (ring / rings, side / sides), no seam duplicated; tangents along the ring.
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

// Loads an OBJ file (scene/obj.cpp): read once, checked line by line, its geometry parsed by
// tinyobjloader from the text. Faces with more than three corners are triangulated. When the
// file has no normals, vertex normals are computed; bad normals in the file are repaired.
// Texture coordinates (`vt`) are kept where the file has them (a corner without one gets
// (0, 0)); an OBJ mesh has no tangents. Errors name the file, and the line where there is one.
Result<Mesh> load_obj(const std::string& path);
// The same for OBJ text already read; `path` names it in errors.
Result<Mesh> parse_obj(const std::string& text, const std::string& path);

}  // namespace grader::scene

#include "spec/task.h"

namespace grader::scene {

// The mesh a scene describes: a procedural shape or an OBJ file.
Result<Mesh> build_mesh(const spec::MeshSpec& mesh);

}  // namespace grader::scene
