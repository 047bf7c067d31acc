#include "oracle/oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <glm/glm.hpp>

namespace grader::oracle {
namespace {

using glm::dvec3;
using glm::dvec4;

struct Light {
  spec::LightKind kind = spec::LightKind::directional;
  dvec3 position{0}, direction{0, 0, -1}, ambient{0}, diffuse{0}, specular{0}, attenuation{1, 0, 0};
  double spot_cos_cutoff = 1, spot_exponent = 0;
};

struct Values {
  bool in_view = true;
  glm::dmat4 projection{1.0}, model_view{1.0}, model{1.0};
  glm::dmat3 normal_matrix{1.0};
  dvec3 eye{0};
  dvec3 ka{0}, kd{0}, ks{0}, ke{0};
  double shininess = 1;
  std::vector<Light> lights;
};

Values read(const scene::SceneState& state) {
  Values v;
  v.in_view = state.space == spec::Space::view;
  v.projection = glm::dmat4(state.projection);
  v.model_view = glm::dmat4(state.model_view);
  v.model = glm::dmat4(state.model);
  // Computed here, in double, from the matrix that places the object in the lighting space.
  v.normal_matrix = glm::transpose(glm::inverse(glm::dmat3(v.in_view ? v.model_view : v.model)));
  v.eye = dvec3(state.camera_position);
  const spec::Material& m = state.material;
  // The object's colour multiplies the three terms of the Phong model (1 when the task has none).
  v.ka = dvec3(m.ka) * dvec3(m.colour);
  v.kd = dvec3(m.kd) * dvec3(m.colour);
  v.ks = dvec3(m.ks) * dvec3(m.colour);
  v.ke = dvec3(m.ke);
  v.shininess = m.shininess;
  for (const scene::LightState& l : state.lights)
    v.lights.push_back({l.kind, dvec3(l.position), dvec3(l.direction), dvec3(l.ambient), dvec3(l.diffuse),
                        dvec3(l.specular), dvec3(l.attenuation), l.spot_cos_cutoff, l.spot_exponent});
  return v;
}

dvec3 safe_normalize(const dvec3& v) {
  const double length = glm::length(v);
  return length > 0 ? v / length : dvec3(0);
}

// What the model sums, from the judged terms.
struct Terms {
  bool ambient = false, diffuse = false, specular = false, emission = false;
};

// The colour of docs/tasks.md section 2 at point p (lighting space) with unit normal n.
dvec3 shade(const spec::Model& model, const Terms& terms, const Values& u, const dvec3& p, const dvec3& n) {
  const dvec3 v = safe_normalize(u.eye - p);
  if (model.headlight) return glm::mix(u.kd / 4.0, u.kd, std::abs(glm::dot(n, v)));
  dvec3 colour(0);
  for (const Light& light : u.lights) {
    // A headlight is a point light at the eye (scene::scene_state puts it there).
    const bool directional = light.kind == spec::LightKind::directional;
    const dvec3 to_light = light.position - p;
    const dvec3 l = directional ? safe_normalize(-light.direction) : safe_normalize(to_light);
    double factor = 1;  // attenuation and spot
    if (!directional && model.attenuation) {
      const double d = glm::length(to_light);
      factor /= light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d;
    }
    if (light.kind == spec::LightKind::spot) {
      const double c = glm::dot(-l, safe_normalize(light.direction));
      factor *= c >= light.spot_cos_cutoff ? std::pow(std::max(c, 0.0), light.spot_exponent) : 0.0;
    }
    const dvec3 ambient = u.ka * light.ambient * (model.ambient_attenuated ? factor : 1.0);
    if (terms.ambient && model.ambient_per_light) colour += ambient;
    const double n_dot_l = glm::dot(n, l);
    if (terms.diffuse) colour += u.kd * light.diffuse * std::max(n_dot_l, 0.0) * factor;
    if (terms.specular && (n_dot_l > 0 || !model.highlight_gated)) {
      double base;
      if (model.highlight == spec::Highlight::blinn) {
        base = std::max(glm::dot(n, safe_normalize(l + v)), 0.0);
      } else {
        const dvec3 r = 2.0 * n_dot_l * n - l;
        base = std::max(glm::dot(r, v), 0.0);
      }
      colour += u.ks * light.specular * std::pow(base, u.shininess) * factor;
    }
  }
  // An ambient term that no light lights: the material's, once.
  if (terms.ambient && !model.ambient_per_light) colour += u.ka;
  if (terms.emission) colour += u.ke;
  return colour;
}

}  // namespace

namespace {

// A point of the object at a pixel centre: the nearest triangle's vertices and their
// perspective-correct weights.
struct Fragment {
  std::size_t at;
  std::uint32_t index[3];
  double weight[3];
  dvec3 face;  // the face normal, turned toward the camera
};

// Rasterizes `mesh` as GL does (pixel centres, perspective-correct weights, the nearest point
// wins; triangles that reach behind the camera are left out), calling `shade` for every point
// that is the nearest so far at its pixel.
template <typename Shade>
void rasterize(const scene::Mesh& mesh, const Values& u, const std::vector<dvec3>& position,
               const std::vector<dvec4>& clip, int width, int height, Shade&& shade) {
  const std::size_t count = mesh.positions.size();
  std::vector<double> depth(static_cast<std::size_t>(width) * height, std::numeric_limits<double>::infinity());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    Fragment f{};
    for (int k = 0; k < 3; ++k) f.index[k] = mesh.indices[t + k];
    if (f.index[0] >= count || f.index[1] >= count || f.index[2] >= count) continue;
    if (clip[f.index[0]].w <= 0 || clip[f.index[1]].w <= 0 || clip[f.index[2]].w <= 0) continue;
    double sx[3], sy[3], sz[3], inv_w[3];
    for (int k = 0; k < 3; ++k) {
      const dvec4& c = clip[f.index[k]];
      inv_w[k] = 1.0 / c.w;
      sx[k] = (c.x * inv_w[k] * 0.5 + 0.5) * width;
      sy[k] = (0.5 - c.y * inv_w[k] * 0.5) * height;  // row 0 at the top
      sz[k] = c.z * inv_w[k];
    }
    const double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({sx[0], sx[1], sx[2]}))));
    const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({sx[0], sx[1], sx[2]}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({sy[0], sy[1], sy[2]}))));
    const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({sy[0], sy[1], sy[2]}))));
    // The face normal, turned toward the camera as normalize(cross(dFdx(p), dFdy(p))) is.
    f.face = safe_normalize(glm::cross(position[f.index[1]] - position[f.index[0]],
                                       position[f.index[2]] - position[f.index[0]]));
    if (glm::dot(f.face, u.eye - position[f.index[0]]) < 0) f.face = -f.face;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        double b[3];
        b[0] = ((sx[1] - px) * (sy[2] - py) - (sx[2] - px) * (sy[1] - py)) / area;
        b[1] = ((sx[2] - px) * (sy[0] - py) - (sx[0] - px) * (sy[2] - py)) / area;
        b[2] = 1.0 - b[0] - b[1];
        if (b[0] < 0 || b[1] < 0 || b[2] < 0) continue;
        const double z = b[0] * sz[0] + b[1] * sz[1] + b[2] * sz[2];
        f.at = static_cast<std::size_t>(y) * width + x;
        if (z < -1 || z > 1 || z >= depth[f.at]) continue;
        depth[f.at] = z;
        // Perspective-correct weights, as GL interpolates smooth varyings.
        double sum = 0;
        for (int k = 0; k < 3; ++k) sum += (f.weight[k] = b[k] * inv_w[k]);
        for (double& weight : f.weight) weight /= sum;
        shade(static_cast<const Fragment&>(f));
      }
    }
  }
}

// Per vertex: the position and normal in the lighting space and the clip position.
struct Vertices {
  std::vector<dvec3> position, normal;
  std::vector<dvec4> clip;
};

Vertices transform(const scene::Mesh& mesh, const Values& u) {
  const std::size_t count = mesh.positions.size();
  Vertices out{std::vector<dvec3>(count), std::vector<dvec3>(count), std::vector<dvec4>(count)};
  for (std::size_t i = 0; i < count; ++i) {
    const dvec4 object(dvec3(mesh.positions[i]), 1.0);
    const dvec4 p = u.model_view * object;
    out.position[i] = u.in_view ? dvec3(p) : dvec3(u.model * object);
    out.normal[i] = u.normal_matrix * dvec3(mesh.normals[i]);
    out.clip[i] = u.projection * p;
  }
  return out;
}

// The normal the model shades a fragment with: the face's, or the vertices' interpolated.
dvec3 fragment_normal(spec::Shading frequency, const Vertices& v, const Fragment& f) {
  if (frequency == spec::Shading::face) return f.face;
  return safe_normalize(f.weight[0] * v.normal[f.index[0]] + f.weight[1] * v.normal[f.index[1]] +
                        f.weight[2] * v.normal[f.index[2]]);
}

dvec3 fragment_position(const Vertices& v, const Fragment& f) {
  return f.weight[0] * v.position[f.index[0]] + f.weight[1] * v.position[f.index[1]] +
         f.weight[2] * v.position[f.index[2]];
}

}  // namespace

Image render(const spec::Task& task, const scene::Mesh& mesh, const scene::SceneState& state, int width,
             int height) {
  const spec::Model& model = task.model;
  Terms terms{task.judged(spec::Term::ambient) != nullptr, task.judged(spec::Term::diffuse) != nullptr,
              task.judged(spec::Term::specular) != nullptr, task.judged(spec::Term::emission) != nullptr};
  const spec::Shading frequency = model.shading;
  const Values u = read(state);
  const Vertices v = transform(mesh, u);
  std::vector<dvec3> vertex_colour;  // Gouraud: the colour per vertex
  if (frequency == spec::Shading::vertex)
    for (std::size_t i = 0; i < v.position.size(); ++i)
      vertex_colour.push_back(shade(model, terms, u, v.position[i], safe_normalize(v.normal[i])));

  Image image(width, height);
  rasterize(mesh, u, v.position, v.clip, width, height, [&](const Fragment& f) {
    dvec3 colour;
    if (frequency == spec::Shading::vertex) {
      colour = f.weight[0] * vertex_colour[f.index[0]] + f.weight[1] * vertex_colour[f.index[1]] +
               f.weight[2] * vertex_colour[f.index[2]];
    } else {
      colour = shade(model, terms, u, fragment_position(v, f), fragment_normal(frequency, v, f));
    }
    float* out = &image.rgba[f.at * 4];
    out[0] = static_cast<float>(colour.x);
    out[1] = static_cast<float>(colour.y);
    out[2] = static_cast<float>(colour.z);
    out[3] = 1.0f;
    image.covered[f.at] = 1;
  });
  return image;
}

Surface surface(const spec::Task& task, const scene::Mesh& mesh, const scene::SceneState& state, int width,
                int height) {
  const Values u = read(state);
  const Vertices v = transform(mesh, u);
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  Surface out{std::vector<glm::vec3>(pixels), std::vector<glm::vec3>(pixels), std::vector<std::uint8_t>(pixels, 0)};
  rasterize(mesh, u, v.position, v.clip, width, height, [&](const Fragment& f) {
    out.position[f.at] = glm::vec3(fragment_position(v, f));
    out.normal[f.at] = glm::vec3(fragment_normal(task.model.shading, v, f));
    out.covered[f.at] = 1;
  });
  return out;
}

}  // namespace grader::oracle
