// Tests for plan/plan: the perturbations whose renders measure the reference's numeric
// sensitivity really turn the light, the normals and the view, and change the exponent and the
// spot cone, each by the angle asked for and nothing else.
#include "plan/plan.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

#include <gtest/gtest.h>

#include "scene/view.h"

namespace grader::plan {
namespace {

constexpr float kDegrees = 0.5f;

spec::Task task_with(spec::LightKind kind) {
  spec::Task task;
  task.name = "perturbed";
  spec::Light light;
  light.name = "lamp";
  light.kind = kind;
  light.direction = {-1.0f, -0.8f, -1.0f};
  light.position = {2.0f, 1.8f, 2.5f};
  light.spot_cutoff_degrees = 20.0f;
  light.spot_exponent = 3.0f;
  light.diffuse = glm::vec3(0.9f);
  task.lights.push_back(light);
  spec::Scene scene;
  scene.name = "sphere";
  scene.model.rotate_degrees = {20.0f, 35.0f, 0.0f};
  scene.model.translate = {0.3f, -0.2f, 0.1f};  // the object's centre is not the origin
  scene.material.shininess = 40.0f;
  scene.lights = {"lamp"};
  task.scenes.push_back(scene);
  return task;
}

template <typename T>
T value(const UniformSet& set, const char* name) {
  const UniformData* d = find_uniform(set, name);
  EXPECT_NE(d, nullptr) << name;
  return d ? std::get<T>(*d) : T{};
}

float angle_degrees(glm::vec3 a, glm::vec3 b) {
  const float c = glm::dot(glm::normalize(a), glm::normalize(b));
  return glm::degrees(std::acos(std::clamp(c, -1.0f, 1.0f)));
}

// The names of the uniforms whose values differ between two sets.
std::vector<std::string> changed(const UniformSet& base, const UniformSet& other) {
  std::vector<std::string> out;
  for (const UniformValue& u : other) {
    const UniformData* b = find_uniform(base, u.name);
    if (b == nullptr || *b != u.value) out.push_back(u.name);
  }
  return out;
}

using Names = std::vector<std::string>;

// Checks the perturbations common to every light kind, from index `first` on: the normals
// turned about two axes, then the view turned about the object's centre, then the exponent.
void expect_normals_view_and_exponent(const UniformSet& base, const std::vector<UniformSet>& p,
                                      std::size_t first) {
  ASSERT_EQ(p.size(), first + 5);
  const glm::mat3 normal = value<glm::mat3>(base, "uNormalMatrix");
  const glm::mat4 model_view = value<glm::mat4>(base, "uModelViewMatrix");
  // A rotation about an axis moves a vector perpendicular to it by the whole angle: view-space z,
  // perpendicular to both axes (x and y).
  const glm::vec3 z(0.0f, 0.0f, 1.0f);
  const glm::vec3 object_normal = glm::inverse(normal) * z;  // turned into z by the normal matrix
  for (std::size_t i = first; i < first + 2; ++i) {
    SCOPED_TRACE("normals " + std::to_string(i - first));
    EXPECT_EQ(changed(base, p[i]), Names{"uNormalMatrix"});
    const glm::vec3 turned = value<glm::mat3>(p[i], "uNormalMatrix") * object_normal;
    EXPECT_NEAR(angle_degrees(z, turned), kDegrees, 0.02f * kDegrees);
    EXPECT_NEAR(glm::length(turned), 1.0f, 1e-4f);  // turned, not scaled
  }
  const glm::vec3 centre = glm::vec3(model_view * glm::vec4(0, 0, 0, 1));
  const glm::vec3 object_point = glm::vec3(glm::inverse(model_view) * glm::vec4(centre + z, 1.0f));
  for (std::size_t i = first + 2; i < first + 4; ++i) {
    SCOPED_TRACE("view " + std::to_string(i - first - 2));
    EXPECT_EQ(changed(base, p[i]), (Names{"uModelViewMatrix", "uNormalMatrix"}));
    const glm::mat4 turned = value<glm::mat4>(p[i], "uModelViewMatrix");
    // The object's centre stays where it is; a point one unit from it moves by the angle.
    EXPECT_NEAR(glm::length(glm::vec3(turned * glm::vec4(0, 0, 0, 1)) - centre), 0.0f, 1e-5f);
    const glm::vec3 moved = glm::vec3(turned * glm::vec4(object_point, 1.0f)) - centre;
    EXPECT_NEAR(angle_degrees(z, moved), kDegrees, 0.02f * kDegrees);
    // The normals turn with the positions.
    const glm::vec3 n_after = value<glm::mat3>(p[i], "uNormalMatrix") * object_normal;
    EXPECT_NEAR(angle_degrees(z, n_after), kDegrees, 0.02f * kDegrees);
    EXPECT_NEAR(angle_degrees(moved, n_after), 0.0f, 0.1f);
  }
  SCOPED_TRACE("exponent");
  EXPECT_EQ(changed(base, p[first + 4]), Names{"uShininess"});
  EXPECT_FLOAT_EQ(value<float>(p[first + 4], "uShininess"), 40.0f * (1.0f + kDegrees / 100.0f));
}

TEST(Perturbations, TurnADirectionalLightsDirectionAboutTwoAxes) {
  const spec::Task task = task_with(spec::LightKind::directional);
  const plan::Setup setup = setups(task, 64, 64).at(0);
  const std::vector<UniformSet> p = perturbations(setup, setup.uniforms, kDegrees);
  ASSERT_GE(p.size(), 2u);
  const glm::vec3 direction = value<glm::vec3>(setup.uniforms, "uLightDirection");
  glm::vec3 turned[2];
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(changed(setup.uniforms, p[i]), Names{"uLightDirection"});
    turned[i] = value<glm::vec3>(p[i], "uLightDirection");
    EXPECT_NEAR(angle_degrees(direction, turned[i]), kDegrees, 0.02f * kDegrees);
  }
  // About two different axes: the two turned directions are not the same.
  EXPECT_GT(angle_degrees(turned[0], turned[1]), 0.5f * kDegrees);
  expect_normals_view_and_exponent(setup.uniforms, p, 2);
}

TEST(Perturbations, TurnAPointLightsPositionAboutTheObjectsCentre) {
  const spec::Task task = task_with(spec::LightKind::point);
  const plan::Setup setup = setups(task, 64, 64).at(0);
  const std::vector<UniformSet> p = perturbations(setup, setup.uniforms, kDegrees);
  ASSERT_GE(p.size(), 2u);
  const glm::vec3 centre = glm::vec3(value<glm::mat4>(setup.uniforms, "uModelViewMatrix")[3]);
  const glm::vec3 offset = value<glm::vec3>(setup.uniforms, "uLightPosition") - centre;
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(changed(setup.uniforms, p[i]), Names{"uLightPosition"});
    const glm::vec3 moved = value<glm::vec3>(p[i], "uLightPosition") - centre;
    EXPECT_NEAR(glm::length(moved), glm::length(offset), 1e-4f);  // as far from the object
    EXPECT_NEAR(angle_degrees(offset, moved), kDegrees, 0.02f * kDegrees);
  }
  expect_normals_view_and_exponent(setup.uniforms, p, 2);
}

TEST(Perturbations, WidenASpotsCone) {
  const spec::Task task = task_with(spec::LightKind::spot);
  const plan::Setup setup = setups(task, 64, 64).at(0);
  const std::vector<UniformSet> p = perturbations(setup, setup.uniforms, kDegrees);
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(changed(setup.uniforms, p[0]), Names{"uLightPosition"});
  EXPECT_EQ(changed(setup.uniforms, p[1]), Names{"uLightPosition"});
  EXPECT_EQ(changed(setup.uniforms, p[2]), Names{"uSpotCosCutoff"});
  const float before = glm::degrees(std::acos(value<float>(setup.uniforms, "uSpotCosCutoff")));
  const float after = glm::degrees(std::acos(value<float>(p[2], "uSpotCosCutoff")));
  EXPECT_NEAR(before, 20.0f, 1e-3f);
  EXPECT_NEAR(after - before, kDegrees, 1e-3f);  // wider, not narrower
  expect_normals_view_and_exponent(setup.uniforms, p, 3);
}

TEST(Perturbations, NoneAtZeroDegrees) {
  const spec::Task task = task_with(spec::LightKind::point);
  const plan::Setup setup = setups(task, 64, 64).at(0);
  EXPECT_TRUE(perturbations(setup, setup.uniforms, 0.0f).empty());
}

TEST(Perturbations, ALightOnTheObjectsCentreStillGivesFiniteValues) {
  // A point light at the object's centre has no direction to turn about: the values stay
  // finite (no normalize of a zero vector).
  spec::Task task = task_with(spec::LightKind::point);
  task.lights[0].position = task.scenes[0].model.translate;
  const plan::Setup setup = setups(task, 64, 64).at(0);
  for (const UniformSet& u : perturbations(setup, setup.uniforms, kDegrees)) {
    const glm::vec3 position = value<glm::vec3>(u, "uLightPosition");
    EXPECT_TRUE(std::isfinite(position.x) && std::isfinite(position.y) && std::isfinite(position.z));
  }
}

}  // namespace
}  // namespace grader::plan
