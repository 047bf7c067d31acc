// The mesh a scene describes.
#include "scene/mesh.h"

namespace grader::scene {

namespace {

Result<Mesh> shape(const spec::MeshSpec& mesh) {
  if (mesh.shape == "sphere") return make_sphere(mesh.slices, mesh.stacks);
  if (mesh.shape == "cube") return make_cube();
  if (mesh.shape == "plane") return make_plane(mesh.divisions);
  if (mesh.shape == "torus") return make_torus(mesh.major, mesh.minor, mesh.rings, mesh.sides);
  return load_obj(mesh.file);
}

}  // namespace

// The shape, moved by its offset in object space (a mesh far from its own origin).
Result<Mesh> build_mesh(const spec::MeshSpec& mesh) {
  Result<Mesh> built = shape(mesh);
  if (built && mesh.offset != glm::vec3(0.0f))
    for (glm::vec3& p : built->positions) p += mesh.offset;
  return built;
}

}  // namespace grader::scene
