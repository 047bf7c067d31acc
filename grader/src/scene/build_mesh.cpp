// The mesh a scene describes.
#include "scene/mesh.h"

namespace grader::scene {

Result<Mesh> build_mesh(const spec::MeshSpec& mesh) {
  if (mesh.shape == "sphere") return make_sphere(mesh.slices, mesh.stacks);
  if (mesh.shape == "cube") return make_cube();
  if (mesh.shape == "plane") return make_plane(mesh.divisions);
  if (mesh.shape == "torus") return make_torus(mesh.major, mesh.minor, mesh.rings, mesh.sides);
  return load_obj(mesh.file);
}

}  // namespace grader::scene
