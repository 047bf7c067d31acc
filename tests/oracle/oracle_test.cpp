#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "grader/grader.h"
#include "judge/compare.h"
#include "oracle/oracle.h"
#include "plan/plan.h"
#include "scene/mesh.h"
#include "scene/view.h"
#include "spec/task.h"

namespace grader::oracle {
namespace {

UniformSet sphere_uniforms() {
  spec::Scene scene;
  scene.material.ka = {0.5f, 0.25f, 0.1f};
  scene.material.kd = {0.8f, 0.4f, 0.2f};
  scene.material.ks = {1.0f, 1.0f, 1.0f};
  scene.material.shininess = 10;
  spec::Light light;
  light.direction = {0, 0, -1};  // travels away from the camera: lights the front
  light.position = {0, 0, 4};    // at the camera
  light.ambient = {1, 1, 1};
  light.diffuse = {1, 1, 1};
  light.specular = {1, 1, 1};
  return scene::scene_uniforms(scene, light, 1.0f);
}

TEST(Oracle, KnowsTheTenTasksOfTheContract) {
  for (const char* name :
       {"headlight", "ambient", "diffuse", "phong", "point", "spot", "blinn", "emission", "gouraud", "flat"})
    EXPECT_TRUE(knows_task(name)) << name;
  EXPECT_FALSE(knows_task("toon"));
  EXPECT_FALSE(render("toon", scene::make_sphere(8, 4), sphere_uniforms(), 8, 8).has_value());
}

TEST(Oracle, AmbientIsKaTimesLaWhereTheSphereCovers) {
  const auto image = render("ambient", scene::make_sphere(32, 16), sphere_uniforms(), 64, 64);
  ASSERT_TRUE(image.has_value());
  std::size_t covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      if (!image->is_covered(x, y)) continue;
      ++covered;
      EXPECT_FLOAT_EQ(image->channel(x, y, 0), 0.5f);
      EXPECT_FLOAT_EQ(image->channel(x, y, 1), 0.25f);
    }
  // A unit sphere 4 away under a 40 degree field of view: radius on screen ~ 64/2 / tan(20deg) / 4 px.
  const double radius = 32.0 / std::tan(20.0 * M_PI / 180.0) / std::sqrt(16.0 - 1.0);
  EXPECT_NEAR(static_cast<double>(covered), M_PI * radius * radius, 0.06 * M_PI * radius * radius);
  EXPECT_FALSE(image->is_covered(0, 0));
}

TEST(Oracle, HeadlightIsKdWhereTheSurfaceFacesTheCamera) {
  const auto image = render("headlight", scene::make_sphere(64, 32), sphere_uniforms(), 64, 64);
  ASSERT_TRUE(image.has_value());
  // The centre faces the camera: mix(kd/4, kd, 1) = kd. Near the rim, |n.v| falls toward kd/4.
  EXPECT_NEAR(image->channel(32, 32, 0), 0.8f, 0.01f);
  float darkest = 1.0f;
  for (int x = 0; x < 64; ++x)
    if (image->is_covered(x, 32)) darkest = std::min(darkest, image->channel(x, 32, 0));
  EXPECT_LT(darkest, 0.45f);
  EXPECT_GT(darkest, 0.2f - 1e-3f);
}

TEST(Oracle, PhongAddsAHighlightThatDiffuseHasNot) {
  const scene::Mesh sphere = scene::make_sphere(48, 24);
  const auto phong = render("phong", sphere, sphere_uniforms(), 64, 64);
  const auto diffuse = render("diffuse", sphere, sphere_uniforms(), 64, 64);
  ASSERT_TRUE(phong && diffuse);
  // Light and camera on the axis: the highlight is at the centre, r.v = 1, S = ks * ls.
  EXPECT_NEAR(phong->channel(32, 32, 0) - diffuse->channel(32, 32, 0), 1.0f, 0.05f);
}

TEST(Oracle, GouraudInterpolatesVertexColoursAndFlatUsesTheFaceNormal) {
  const scene::Mesh coarse = scene::make_sphere(6, 4);
  const auto point = render("point", coarse, sphere_uniforms(), 64, 64);
  const auto gouraud = render("gouraud", coarse, sphere_uniforms(), 64, 64);
  const auto flat = render("flat", coarse, sphere_uniforms(), 64, 64);
  ASSERT_TRUE(point && gouraud && flat);
  float most_different = 0;
  for (std::size_t i = 0; i < point->rgba.size(); ++i) {
    EXPECT_TRUE(std::isfinite(gouraud->rgba[i]) && std::isfinite(flat->rgba[i]));
    most_different = std::max(most_different, std::abs(point->rgba[i] - gouraud->rgba[i]));
  }
  EXPECT_GT(most_different, 0.05f);  // the frequencies differ visibly on a coarse mesh
  // Flat: inside one triangle the normal is constant, so with a directional-like far light
  // neighbouring pixels of a face differ little; at a face edge the colour jumps.
  bool jump = false;
  for (int x = 1; x < 64; ++x)
    if (flat->is_covered(x, 32) && flat->is_covered(x - 1, 32) &&
        std::abs(flat->channel(x, 32, 0) - flat->channel(x - 1, 32, 0)) > 0.05f)
      jump = true;
  EXPECT_TRUE(jump);
}

TEST(Oracle, ADegenerateMeshGivesNoNan) {
  scene::Mesh mesh;
  mesh.positions = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.normals = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  mesh.indices = {0, 1, 2, 3, 4, 5, 0, 1, 99};
  for (const char* task : {"phong", "spot", "flat", "gouraud", "headlight"}) {
    const auto image = render(task, mesh, sphere_uniforms(), 32, 32);
    ASSERT_TRUE(image.has_value());
    for (float v : image->rgba) EXPECT_FALSE(std::isnan(v)) << task;
  }
}

}  // namespace
}  // namespace grader::oracle

namespace grader::oracle {
namespace {

bool finite(const UniformData& value) {
  return std::visit(
      [](const auto& v) {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, float>) {
          return std::isfinite(v);
        } else {
          const float* p = glm::value_ptr(v);
          for (std::size_t i = 0; i < sizeof(v) / sizeof(float); ++i)
            if (!std::isfinite(p[i])) return false;
          return true;
        }
      },
      value);
}

// The first uniform that is not finite, or "" when all are.
std::string non_finite_uniform(const UniformSet& uniforms) {
  for (const UniformValue& u : uniforms)
    if (!finite(u.value)) return u.name;
  return "";
}

// How many covered pixels of an image hold NaN or Inf.
std::size_t non_finite_pixels(const Image& image) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < image.pixel_count(); ++i)
    if (image.covered[i] && !(std::isfinite(image.rgba[i * 4]) && std::isfinite(image.rgba[i * 4 + 1]) &&
                              std::isfinite(image.rgba[i * 4 + 2])))
      ++n;
  return n;
}

class ShippedTask : public ::testing::TestWithParam<std::string> {};

// Every scene of every shipped task, the hard cases among them (grazing light, light behind or
// on the surface, exponents of 1 and 1000, millimetre and kilometre scales, mirrored and
// degenerate meshes): the grader's own CPU code gives finite numbers. The planner's uniforms
// and their perturbations, the meshes, the CPU oracle's renders of every pass, and the
// sensitivity and tolerance images made from the oracle's renders of the perturbations.
TEST_P(ShippedTask, TheGradersOwnNumbersAreFiniteOnEveryScene) {
  const auto task = load_task(GetParam());
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  ASSERT_TRUE(knows_task(task->name));
  const int size = task->resolution;
  std::vector<scene::Mesh> meshes;
  for (const spec::Scene& scene : task->scenes) {
    Result<scene::Mesh> mesh = scene::build_mesh(scene.mesh);
    ASSERT_TRUE(mesh.has_value()) << format_problem(mesh.error());
    for (std::size_t i = 0; i < mesh->positions.size(); ++i) {
      const glm::vec3 p = mesh->positions[i], n = mesh->normals[i];
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << scene.name;
      // Zero-length normals are repaired from the faces: every normal is a unit vector.
      ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f) << scene.name << " vertex " << i;
    }
    meshes.push_back(std::move(*mesh));
  }
  for (const plan::Setup& setup : plan::setups(*task, size, size)) {
    SCOPED_TRACE(spec::setup_label(setup.name));
    for (const plan::Pass& pass : plan::standard_passes(*task)) {
      SCOPED_TRACE(pass.name);
      const UniformSet uniforms = plan::pass_uniforms(setup, pass);
      EXPECT_EQ(non_finite_uniform(uniforms), "");
      const std::optional<Image> image = render(task->name, meshes[setup.scene], uniforms, size, size);
      ASSERT_TRUE(image.has_value());
      EXPECT_GT(std::count(image->covered.begin(), image->covered.end(), 1), 100);  // the object is seen
      EXPECT_EQ(non_finite_pixels(*image), 0u);
      if (pass.kind != plan::PassKind::isolated) continue;
      const spec::JudgedTerm* judged = task->judged(pass.terms.front());
      ASSERT_NE(judged, nullptr);
      const std::vector<UniformSet> changed =
          plan::perturbations(setup, uniforms, judged->tolerance.sensitivity_degrees);
      EXPECT_GE(changed.size(), 6u);  // the light, the normals and the view, each two ways
      std::vector<Image> perturbed;
      for (const UniformSet& u : changed) {
        EXPECT_EQ(non_finite_uniform(u), "");
        std::optional<Image> other = render(task->name, meshes[setup.scene], u, size, size);
        ASSERT_TRUE(other.has_value());
        EXPECT_EQ(non_finite_pixels(*other), 0u);
        perturbed.push_back(std::move(*other));
      }
      const std::vector<float> sensitivity = judge::sensitivity_image(*image, perturbed);
      const std::vector<float> tolerance = judge::tolerance_image(*image, judged->tolerance, sensitivity);
      ASSERT_EQ(tolerance.size(), image->pixel_count());
      std::size_t bad = 0;
      for (std::size_t i = 0; i < tolerance.size(); ++i)
        if (!std::isfinite(sensitivity[i]) || !std::isfinite(tolerance[i]) || tolerance[i] <= 0) ++bad;
      EXPECT_EQ(bad, 0u);
    }
  }
}

std::string task_name(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

INSTANTIATE_TEST_SUITE_P(Tasks, ShippedTask,
                         ::testing::Values("headlight", "ambient", "diffuse", "phong", "point", "spot",
                                           "blinn", "emission", "gouraud", "flat"),
                         task_name);

}  // namespace
}  // namespace grader::oracle
