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

enum class Model { headlight, ambient, diffuse, phong, point, spot, blinn, emission, gouraud, flat };
enum class Frequency { fragment, vertex, face };

std::optional<Model> model_of(const std::string& name) {
  static const std::pair<const char*, Model> names[] = {
      {"headlight", Model::headlight}, {"ambient", Model::ambient},
      {"diffuse", Model::diffuse},     {"phong", Model::phong},
      {"point", Model::point},         {"spot", Model::spot},
      {"blinn", Model::blinn},         {"emission", Model::emission},
      {"gouraud", Model::gouraud},     {"flat", Model::flat}};
  for (const auto& [n, m] : names)
    if (name == n) return m;
  return std::nullopt;
}

struct Values {
  glm::dmat4 projection{1.0}, model_view{1.0};
  glm::dmat3 normal_matrix{1.0};
  dvec3 ka{0}, kd{0}, ks{0}, ke{0}, la{0}, ld{0}, ls{0}, light_position{0}, light_direction{0, 0, -1};
  double shininess = 1, spot_cos_cutoff = 0, spot_exponent = 0;
};

Values read(const UniformSet& uniforms) {
  Values v;
  auto vec = [&](const char* name, dvec3& out) {
    if (const UniformData* d = find_uniform(uniforms, name)) out = dvec3(std::get<glm::vec3>(*d));
  };
  auto num = [&](const char* name, double& out) {
    if (const UniformData* d = find_uniform(uniforms, name)) out = std::get<float>(*d);
  };
  if (const UniformData* d = find_uniform(uniforms, "uProjectionMatrix"))
    v.projection = glm::dmat4(std::get<glm::mat4>(*d));
  if (const UniformData* d = find_uniform(uniforms, "uModelViewMatrix"))
    v.model_view = glm::dmat4(std::get<glm::mat4>(*d));
  v.normal_matrix = glm::transpose(glm::inverse(glm::dmat3(v.model_view)));  // computed here, in double
  vec("uKa", v.ka);
  vec("uKd", v.kd);
  vec("uKs", v.ks);
  vec("uKe", v.ke);
  vec("uLightAmbient", v.la);
  vec("uLightDiffuse", v.ld);
  vec("uLightSpecular", v.ls);
  vec("uLightPosition", v.light_position);
  vec("uLightDirection", v.light_direction);
  num("uShininess", v.shininess);
  num("uSpotCosCutoff", v.spot_cos_cutoff);
  num("uSpotExponent", v.spot_exponent);
  return v;
}

dvec3 safe_normalize(const dvec3& v) {
  const double length = glm::length(v);
  return length > 0 ? v / length : dvec3(0);
}

// The colour of docs/tasks.md section 2 at view-space point p with unit normal n.
dvec3 shade(Model model, const Values& u, const dvec3& p, const dvec3& n) {
  const dvec3 v = safe_normalize(-p);
  if (model == Model::headlight) return glm::mix(u.kd / 4.0, u.kd, std::abs(glm::dot(n, v)));
  const dvec3 ambient = u.ka * u.la;
  if (model == Model::ambient) return ambient;
  const bool directional = model == Model::diffuse || model == Model::phong;
  const dvec3 l = directional ? safe_normalize(-u.light_direction) : safe_normalize(u.light_position - p);
  const double n_dot_l = glm::dot(n, l);
  dvec3 diffuse = u.kd * u.ld * std::max(n_dot_l, 0.0);
  if (model == Model::diffuse) return ambient + diffuse;
  dvec3 specular(0);
  if (n_dot_l > 0) {
    double base;
    if (model == Model::blinn) {
      base = std::max(glm::dot(n, safe_normalize(l + v)), 0.0);
    } else {
      const dvec3 r = 2.0 * n_dot_l * n - l;
      base = std::max(glm::dot(r, v), 0.0);
    }
    specular = u.ks * u.ls * std::pow(base, u.shininess);
  }
  if (model == Model::spot) {
    const double c = glm::dot(-l, safe_normalize(u.light_direction));
    const double factor = c >= u.spot_cos_cutoff ? std::pow(std::max(c, 0.0), u.spot_exponent) : 0.0;
    diffuse *= factor;
    specular *= factor;
  }
  dvec3 colour = ambient + diffuse + specular;
  if (model == Model::emission) colour += u.ke;
  return colour;
}

Model lit_model(Model model) {
  return model == Model::gouraud || model == Model::flat ? Model::point : model;
}

}  // namespace

bool knows_task(const std::string& task_name) { return model_of(task_name).has_value(); }

std::optional<Image> render(const std::string& task_name, const scene::Mesh& mesh, const UniformSet& uniforms,
                            int width, int height) {
  const std::optional<Model> found = model_of(task_name);
  if (!found) return std::nullopt;
  const Model model = lit_model(*found);
  const Frequency frequency = *found == Model::gouraud ? Frequency::vertex
                              : *found == Model::flat  ? Frequency::face
                                                       : Frequency::fragment;
  const Values u = read(uniforms);

  // Per vertex: view-space position and normal, clip position, and (Gouraud) the colour.
  const std::size_t count = mesh.positions.size();
  std::vector<dvec3> view_position(count), view_normal(count), vertex_colour(count);
  std::vector<dvec4> clip(count);
  for (std::size_t i = 0; i < count; ++i) {
    const dvec4 p = u.model_view * dvec4(dvec3(mesh.positions[i]), 1.0);
    view_position[i] = dvec3(p);
    view_normal[i] = u.normal_matrix * dvec3(mesh.normals[i]);
    clip[i] = u.projection * p;
    if (frequency == Frequency::vertex)
      vertex_colour[i] = shade(model, u, view_position[i], safe_normalize(view_normal[i]));
  }

  Image image(width, height);
  std::vector<double> depth(static_cast<std::size_t>(width) * height,
                            std::numeric_limits<double>::infinity());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t index[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    if (index[0] >= count || index[1] >= count || index[2] >= count) continue;
    if (clip[index[0]].w <= 0 || clip[index[1]].w <= 0 || clip[index[2]].w <= 0) continue;
    double sx[3], sy[3], sz[3], inv_w[3];
    for (int k = 0; k < 3; ++k) {
      const dvec4& c = clip[index[k]];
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
    dvec3 face = safe_normalize(glm::cross(view_position[index[1]] - view_position[index[0]],
                                           view_position[index[2]] - view_position[index[0]]));
    if (glm::dot(face, -view_position[index[0]]) < 0) face = -face;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        double b[3];
        b[0] = ((sx[1] - px) * (sy[2] - py) - (sx[2] - px) * (sy[1] - py)) / area;
        b[1] = ((sx[2] - px) * (sy[0] - py) - (sx[0] - px) * (sy[2] - py)) / area;
        b[2] = 1.0 - b[0] - b[1];
        if (b[0] < 0 || b[1] < 0 || b[2] < 0) continue;
        const double z = b[0] * sz[0] + b[1] * sz[1] + b[2] * sz[2];
        const std::size_t at = image.index(x, y);
        if (z < -1 || z > 1 || z >= depth[at]) continue;
        depth[at] = z;
        // Perspective-correct weights, as GL interpolates smooth varyings.
        double w[3], sum = 0;
        for (int k = 0; k < 3; ++k) sum += (w[k] = b[k] * inv_w[k]);
        for (double& weight : w) weight /= sum;
        dvec3 colour;
        if (frequency == Frequency::vertex) {
          colour = w[0] * vertex_colour[index[0]] + w[1] * vertex_colour[index[1]] +
                   w[2] * vertex_colour[index[2]];
        } else {
          const dvec3 p = w[0] * view_position[index[0]] + w[1] * view_position[index[1]] +
                          w[2] * view_position[index[2]];
          const dvec3 n = frequency == Frequency::face
                              ? face
                              : safe_normalize(w[0] * view_normal[index[0]] + w[1] * view_normal[index[1]] +
                                               w[2] * view_normal[index[2]]);
          colour = shade(model, u, p, n);
        }
        float* out = &image.rgba[at * 4];
        out[0] = static_cast<float>(colour.x);
        out[1] = static_cast<float>(colour.y);
        out[2] = static_cast<float>(colour.z);
        out[3] = 1.0f;
        image.covered[at] = 1;
      }
    }
  }
  return image;
}

}  // namespace grader::oracle
