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
#include "support/course_framework.h"

namespace grader::plan {
namespace {

constexpr float kDegrees = 0.5f;

spec::Task task_with(spec::LightKind kind) {
  spec::Task task = testing::course_framework_task();
  task.name = "perturbed";
  spec::Light light;
  light.kind = kind;
  light.direction = {-1.0f, -0.8f, -1.0f};
  light.position = {2.0f, 1.8f, 2.5f};
  light.spot_cutoff_degrees = 20.0f;
  light.spot_exponent = 3.0f;
  light.diffuse = glm::vec3(0.9f);
  task.lights.push_back({"lamp", {light}, "", {}});
  spec::Scene scene;
  scene.name = "sphere";
  scene.model.rotate_degrees = {20.0f, 35.0f, 0.0f};
  scene.model.translate = {0.3f, -0.2f, 0.1f};  // the object's centre is not the origin
  scene.material.shininess = 40.0f;
  scene.lights = {"lamp"};
  task.scenes.push_back(scene);
  return task;
}

// The setup's values and their perturbations under the course framework's names.
UniformSet uniforms_of(const spec::Task& task, const Setup& setup) {
  return bind(task.interface, setup.state);
}
std::vector<UniformSet> perturbed(const spec::Task& task, const Setup& setup, float degrees) {
  std::vector<UniformSet> out;
  for (const scene::SceneState& state : perturbations(task, setup.state, degrees))
    out.push_back(bind(task.interface, state));
  return out;
}

template <typename T>
T value(const UniformSet& set, const char* name) {
  const UniformData* d = find_uniform(set, name);
  EXPECT_NE(d, nullptr) << name;
  return d ? std::get<T>(*d) : T{};
}

// A light's position: set with its w (1 at a point or spot light, 0 for a directional light,
// whose xyz is then the way toward it); `w` is checked.
glm::vec3 position_value(const UniformSet& set, const char* name, float w = 1.0f) {
  const glm::vec4 p = value<glm::vec4>(set, name);
  EXPECT_EQ(p.w, w) << name;
  return glm::vec3(p);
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
  const UniformSet base = uniforms_of(task, setup);
  const std::vector<UniformSet> p = perturbed(task, setup, kDegrees);
  ASSERT_GE(p.size(), 2u);
  const glm::vec3 direction = value<glm::vec3>(base, "uLightDirection");
  glm::vec3 turned[2];
  for (std::size_t i = 0; i < 2; ++i) {
    // The position of a directional light is the way toward it (w = 0): it turns alike.
    EXPECT_EQ(changed(base, p[i]), (Names{"uLightPosition", "uLightDirection"}));
    turned[i] = value<glm::vec3>(p[i], "uLightDirection");
    EXPECT_EQ(position_value(p[i], "uLightPosition", 0.0f), -turned[i]);
    EXPECT_NEAR(angle_degrees(direction, turned[i]), kDegrees, 0.02f * kDegrees);
  }
  // About two different axes: the two turned directions are not the same.
  EXPECT_GT(angle_degrees(turned[0], turned[1]), 0.5f * kDegrees);
  expect_normals_view_and_exponent(base, p, 2);
}

TEST(Perturbations, TurnAPointLightsPositionAboutTheObjectsCentre) {
  const spec::Task task = task_with(spec::LightKind::point);
  const plan::Setup setup = setups(task, 64, 64).at(0);
  const UniformSet base = uniforms_of(task, setup);
  const std::vector<UniformSet> p = perturbed(task, setup, kDegrees);
  ASSERT_GE(p.size(), 2u);
  const glm::vec3 centre = glm::vec3(value<glm::mat4>(base, "uModelViewMatrix")[3]);
  const glm::vec3 offset = position_value(base, "uLightPosition") - centre;
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(changed(base, p[i]), Names{"uLightPosition"});
    const glm::vec3 moved = position_value(p[i], "uLightPosition") - centre;
    EXPECT_NEAR(glm::length(moved), glm::length(offset), 1e-4f);  // as far from the object
    EXPECT_NEAR(angle_degrees(offset, moved), kDegrees, 0.02f * kDegrees);
  }
  expect_normals_view_and_exponent(base, p, 2);
}

TEST(Perturbations, WidenASpotsCone) {
  const spec::Task task = task_with(spec::LightKind::spot);
  const plan::Setup setup = setups(task, 64, 64).at(0);
  const UniformSet base = uniforms_of(task, setup);
  const std::vector<UniformSet> p = perturbed(task, setup, kDegrees);
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(changed(base, p[0]), Names{"uLightPosition"});
  EXPECT_EQ(changed(base, p[1]), Names{"uLightPosition"});
  EXPECT_EQ(changed(base, p[2]), Names{"uSpotCosCutoff"});
  const float before = glm::degrees(std::acos(value<float>(base, "uSpotCosCutoff")));
  const float after = glm::degrees(std::acos(value<float>(p[2], "uSpotCosCutoff")));
  EXPECT_NEAR(before, 20.0f, 1e-3f);
  EXPECT_NEAR(after - before, kDegrees, 1e-3f);  // wider, not narrower
  expect_normals_view_and_exponent(base, p, 3);
}

TEST(Perturbations, NoneAtZeroDegrees) {
  const spec::Task task = task_with(spec::LightKind::point);
  const plan::Setup setup = setups(task, 64, 64).at(0);
  EXPECT_TRUE(perturbations(task, setup.state, 0.0f).empty());
}

TEST(Perturbations, ALightOnTheObjectsCentreStillGivesFiniteValues) {
  // A point light at the object's centre has no direction to turn about: the values stay
  // finite (no normalize of a zero vector).
  spec::Task task = task_with(spec::LightKind::point);
  task.lights[0].lights[0].position = task.scenes[0].model.translate;
  const plan::Setup setup = setups(task, 64, 64).at(0);
  for (const UniformSet& u : perturbed(task, setup, kDegrees)) {
    const glm::vec3 position = position_value(u, "uLightPosition");
    EXPECT_TRUE(std::isfinite(position.x) && std::isfinite(position.y) && std::isfinite(position.z));
  }
}

}  // namespace
}  // namespace grader::plan

namespace grader::plan {
namespace {

// Two lights of one setup, one colour each or an intensity per term.
spec::Task two_light_task(bool shared_colour) {
  spec::Task task = testing::course_framework_task();
  spec::Interface& in = task.interface;
  in.uniforms.clear();
  in.uniforms.push_back({spec::Role::ka, 0, "ka", {}});
  in.uniforms.push_back({spec::Role::kd, 0, "kd", {}});
  for (int light = 0; light < 2; ++light) {
    const std::string at = "lights[" + std::to_string(light) + "].";
    if (shared_colour) {
      in.uniforms.push_back({spec::Role::light_colour, light, at + "colour", {}});
    } else {
      in.uniforms.push_back({spec::Role::light_ambient, light, at + "ambient", {}});
      in.uniforms.push_back({spec::Role::light_diffuse, light, at + "diffuse", {}});
    }
  }
  in.light_slots = 2;
  task.terms = {{spec::Term::ambient, 1.0, {}}, {spec::Term::diffuse, 1.0, {}}};
  spec::Light light;
  light.ambient = light.diffuse = light.specular = glm::vec3(0.5f);
  task.lights.push_back({"two", {light, light}, "", {}});
  spec::Scene scene;
  scene.name = "sphere";
  scene.material.ka = scene.material.kd = glm::vec3(0.4f);
  scene.lights = {"two"};
  task.scenes.push_back(scene);
  return task;
}

// Isolating a term zeroes its coefficient and its intensity on every light; with one light
// colour for every term, only the coefficient, and the colour stays on.
TEST(Passes, IsolationZeroesEveryLightOrWithOneColourOnlyTheCoefficient) {
  for (bool shared : {false, true}) {
    SCOPED_TRACE(shared ? "one colour" : "per term");
    const spec::Task task = two_light_task(shared);
    const plan::Setup setup = setups(task, 32, 32).at(0);
    const UniformSet diffuse = pass_uniforms(task, setup, isolated_pass(spec::Term::diffuse));
    EXPECT_EQ(value<glm::vec3>(diffuse, "ka"), glm::vec3(0.0f));
    EXPECT_EQ(value<glm::vec3>(diffuse, "kd"), glm::vec3(0.4f));
    for (const char* light : {"lights[0].", "lights[1]."}) {
      if (shared) {
        EXPECT_EQ(value<glm::vec3>(diffuse, (std::string(light) + "colour").c_str()), glm::vec3(0.5f));
      } else {
        EXPECT_EQ(value<glm::vec3>(diffuse, (std::string(light) + "ambient").c_str()), glm::vec3(0.0f));
        EXPECT_EQ(value<glm::vec3>(diffuse, (std::string(light) + "diffuse").c_str()), glm::vec3(0.5f));
      }
    }
  }
}

// A slot the setup does not fill is dark: no intensity.
TEST(Passes, ALightSlotTheSetupLeavesEmptyIsDark) {
  spec::Task task = two_light_task(false);
  task.lights[0].lights.pop_back();
  const plan::Setup setup = setups(task, 32, 32).at(0);
  const UniformSet full = pass_uniforms(task, setup, full_pass());
  EXPECT_EQ(value<glm::vec3>(full, "lights[0].diffuse"), glm::vec3(0.5f));
  EXPECT_EQ(value<glm::vec3>(full, "lights[1].diffuse"), glm::vec3(0.0f));
  EXPECT_EQ(value<glm::vec3>(full, "lights[1].ambient"), glm::vec3(0.0f));
}

// In world space the lights stay where the scene puts them and the camera is at its eye; the
// normal matrix is the model matrix's.
TEST(Passes, WorldSpaceSetsTheModelViewProjectionAndCameraConsistently) {
  spec::Task task = task_with(spec::LightKind::point);
  task.interface.space = spec::Space::world;
  task.interface.uniforms.push_back({spec::Role::model, 0, "uModel", {}});
  task.interface.uniforms.push_back({spec::Role::view, 0, "uView", {}});
  task.interface.uniforms.push_back({spec::Role::camera_position, 0, "uEye", {}});
  const plan::Setup setup = setups(task, 64, 64).at(0);
  const UniformSet u = pass_uniforms(task, setup, full_pass());
  const glm::mat4 model = value<glm::mat4>(u, "uModel"), view = value<glm::mat4>(u, "uView");
  const glm::mat4 model_view = value<glm::mat4>(u, "uModelViewMatrix");
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR((view * model)[c][r], model_view[c][r], 1e-5f);
  EXPECT_EQ(position_value(u, "uLightPosition"), glm::vec3(2.0f, 1.8f, 2.5f));
  EXPECT_EQ(value<glm::vec3>(u, "uEye"), task.scenes[0].camera.eye);
  // The eye seen from the camera is the origin.
  EXPECT_NEAR(glm::length(glm::vec3(view * glm::vec4(task.scenes[0].camera.eye, 1.0f))), 0.0f, 1e-5f);
  const glm::mat3 normal = value<glm::mat3>(u, "uNormalMatrix");
  const glm::mat3 expected = glm::transpose(glm::inverse(glm::mat3(model)));
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(normal[c][r], expected[c][r], 1e-5f);
}

}  // namespace
}  // namespace grader::plan

namespace grader::plan {
namespace {

void expect_near_matrix(const glm::mat4& actual, const glm::mat4& expected, float tolerance = 1e-5f) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(actual[c][r], expected[c][r], tolerance) << "column " << c << " row " << r;
}

// The matrices that join several spaces: projection * model_view and projection * view, as the
// state has them and as the scene's camera and transform make them.
TEST(Bind, TheJoinedMatricesAreProductsOfTheStatesMatrices) {
  spec::Task task = task_with(spec::LightKind::point);
  task.scenes[0].camera.eye = {1.0f, 1.5f, 3.5f};
  task.interface.uniforms.push_back({spec::Role::model_view_projection, 0, "uMVP", {}});
  task.interface.uniforms.push_back({spec::Role::view_projection, 0, "uVP", {}});
  const plan::Setup setup = setups(task, 64, 48).at(0);
  const UniformSet u = bind(task.interface, setup.state);
  const glm::mat4 mvp = value<glm::mat4>(u, "uMVP"), vp = value<glm::mat4>(u, "uVP");
  expect_near_matrix(mvp, setup.state.projection * setup.state.model_view, 1e-6f);
  expect_near_matrix(vp, setup.state.projection * setup.state.view, 1e-6f);
  const spec::Scene& scene = task.scenes[0];
  const glm::mat4 projection = scene::projection_matrix(scene.camera, 64.0f / 48.0f);
  const glm::mat4 view = scene::view_matrix(scene.camera);
  expect_near_matrix(mvp, projection * view * scene::model_matrix(scene.model));
  expect_near_matrix(vp, projection * view);
  // Not the identity, nor one of the factors alone.
  EXPECT_NE(mvp, setup.state.projection);
  EXPECT_NE(vp, setup.state.projection);
  EXPECT_NE(mvp, vp);
}

// light_count: how many lights the setup has, an int, whatever the slots declared.
TEST(Bind, TheLightCountIsTheSetupsNumberOfLights) {
  spec::Task task = two_light_task(false);
  task.interface.uniforms.push_back({spec::Role::light_count, 0, "numused", {}});
  task.lights.push_back({"one", {task.lights[0].lights[0]}, "", {}});
  task.scenes[0].lights = {"two", "one"};
  const std::vector<plan::Setup> all = setups(task, 32, 32);
  ASSERT_EQ(all.size(), 2u);
  const UniformSet two = bind(task.interface, all[0].state);
  const UniformSet one = bind(task.interface, all[1].state);
  ASSERT_NE(find_uniform(two, "numused"), nullptr);
  EXPECT_TRUE(std::holds_alternative<int>(*find_uniform(two, "numused")));
  EXPECT_EQ(value<int>(two, "numused"), 2);
  EXPECT_EQ(value<int>(one, "numused"), 1);
  // Every pass of a setup, the dark one too: the lights are there, however dark.
  EXPECT_EQ(value<int>(pass_uniforms(task, all[0], dark_pass()), "numused"), 2);
}

// light_position: a vec4, (position, 1) at a point or spot light and (-direction, 0) for a
// directional light, in the lighting space.
TEST(Bind, ALightPositionIsAVec4WhoseWSaysTheLightsKind) {
  for (spec::LightKind kind : {spec::LightKind::point, spec::LightKind::spot}) {
    SCOPED_TRACE(spec::light_kind_name(kind));
    const spec::Task task = task_with(kind);
    const plan::Setup setup = setups(task, 32, 32).at(0);
    const UniformSet u = bind(task.interface, setup.state);
    ASSERT_NE(find_uniform(u, "uLightPosition"), nullptr);
    ASSERT_TRUE(std::holds_alternative<glm::vec4>(*find_uniform(u, "uLightPosition")));
    const glm::vec4 position = value<glm::vec4>(u, "uLightPosition");
    EXPECT_EQ(position, glm::vec4(setup.state.lights[0].position, 1.0f));
    // View space: the world position seen from the camera.
    const glm::vec4 seen = scene::view_matrix(task.scenes[0].camera) * glm::vec4(2.0f, 1.8f, 2.5f, 1.0f);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(position[i], seen[i], 1e-5f) << i;
  }
  const spec::Task task = task_with(spec::LightKind::directional);
  const plan::Setup setup = setups(task, 32, 32).at(0);
  const UniformSet u = bind(task.interface, setup.state);
  const glm::vec4 position = value<glm::vec4>(u, "uLightPosition");
  EXPECT_EQ(position, glm::vec4(-setup.state.lights[0].direction, 0.0f));
  EXPECT_EQ(glm::vec3(position), -value<glm::vec3>(u, "uLightDirection"));
  // The way toward the light, in view space, a unit vector.
  const glm::vec3 toward =
      glm::normalize(glm::mat3(scene::view_matrix(task.scenes[0].camera)) * glm::vec3(1.0f, 0.8f, 1.0f));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(position[i], toward[i], 1e-5f) << i;
}

// One intensity for the diffuse and specular terms (light_intensity, beside light_ambient).
spec::Task intensity_task() {
  spec::Task task = testing::course_framework_task();
  spec::Interface& in = task.interface;
  in.uniforms.clear();
  in.uniforms.push_back({spec::Role::ka, 0, "Material.Ka", {}});
  in.uniforms.push_back({spec::Role::kd, 0, "Material.Kd", {}});
  in.uniforms.push_back({spec::Role::ks, 0, "Material.Ks", {}});
  in.uniforms.push_back({spec::Role::light_ambient, 0, "Light.La", {}});
  in.uniforms.push_back({spec::Role::light_intensity, 0, "Light.L", {}});
  in.light_slots = 1;
  task.terms = {
      {spec::Term::ambient, 1.0, {}}, {spec::Term::diffuse, 1.0, {}}, {spec::Term::specular, 1.0, {}}};
  spec::Light light;
  light.ambient = glm::vec3(0.2f);
  light.diffuse = light.specular = glm::vec3(0.7f);
  task.lights.push_back({"key", {light}, "", {}});
  spec::Scene scene;
  scene.name = "sphere";
  scene.material.ka = glm::vec3(0.3f);
  scene.material.kd = glm::vec3(0.4f);
  scene.material.ks = glm::vec3(0.5f);
  scene.lights = {"key"};
  task.scenes.push_back(scene);
  return task;
}

// Isolating a term zeroes its coefficient; the light's intensity too, unless another term
// shares it: the one intensity lights the diffuse and the specular terms, the ambient one only
// the ambient term.
TEST(Passes, OneIntensityForDiffuseAndSpecularStaysOnWhenEitherIsOff) {
  const spec::Task task = intensity_task();
  const plan::Setup setup = setups(task, 32, 32).at(0);
  const scene::SceneState diffuse = pass_state(task, setup, isolated_pass(spec::Term::diffuse));
  EXPECT_EQ(diffuse.material.kd, glm::vec3(0.4f));
  EXPECT_EQ(diffuse.material.ka, glm::vec3(0.0f));
  EXPECT_EQ(diffuse.material.ks, glm::vec3(0.0f));  // the specular term off by its coefficient
  EXPECT_EQ(diffuse.lights.at(0).diffuse, glm::vec3(0.7f));
  EXPECT_EQ(diffuse.lights.at(0).specular, glm::vec3(0.7f));
  EXPECT_EQ(diffuse.lights.at(0).ambient, glm::vec3(0.0f));  // the ambient term off by its intensity too
  const UniformSet diffuse_uniforms = pass_uniforms(task, setup, isolated_pass(spec::Term::diffuse));
  EXPECT_EQ(value<glm::vec3>(diffuse_uniforms, "Light.L"), glm::vec3(0.7f));
  EXPECT_EQ(value<glm::vec3>(diffuse_uniforms, "Light.La"), glm::vec3(0.0f));
  EXPECT_EQ(value<glm::vec3>(diffuse_uniforms, "Material.Kd"), glm::vec3(0.4f));

  const scene::SceneState specular = pass_state(task, setup, isolated_pass(spec::Term::specular));
  EXPECT_EQ(specular.material.kd, glm::vec3(0.0f));
  EXPECT_EQ(specular.material.ks, glm::vec3(0.5f));
  EXPECT_EQ(specular.lights.at(0).diffuse, glm::vec3(0.7f));
  EXPECT_EQ(specular.lights.at(0).ambient, glm::vec3(0.0f));

  const scene::SceneState ambient = pass_state(task, setup, isolated_pass(spec::Term::ambient));
  EXPECT_EQ(ambient.material.ka, glm::vec3(0.3f));
  EXPECT_EQ(ambient.lights.at(0).ambient, glm::vec3(0.2f));
  EXPECT_EQ(ambient.material.kd, glm::vec3(0.0f));
  EXPECT_EQ(ambient.material.ks, glm::vec3(0.0f));
  EXPECT_EQ(value<glm::vec3>(pass_uniforms(task, setup, isolated_pass(spec::Term::ambient)), "Light.L"),
            glm::vec3(0.7f));

  // The dark pass: every coefficient off, and the ambient intensity with it.
  const scene::SceneState dark = pass_state(task, setup, dark_pass());
  EXPECT_EQ(dark.material.ka + dark.material.kd + dark.material.ks, glm::vec3(0.0f));
  EXPECT_EQ(dark.lights.at(0).ambient, glm::vec3(0.0f));
  // with_terms, the oracle's switch, does the same.
  const scene::SceneState only_diffuse = with_terms(task, setup.state, {spec::Term::diffuse});
  EXPECT_EQ(only_diffuse.lights.at(0).diffuse, glm::vec3(0.7f));
  EXPECT_EQ(only_diffuse.lights.at(0).ambient, glm::vec3(0.0f));
  EXPECT_EQ(only_diffuse.material.ks, glm::vec3(0.0f));

  // Without light_intensity (an intensity per term), isolating the diffuse term zeroes the
  // light's specular intensity as well.
  spec::Task per_term = task;
  per_term.interface.uniforms.back() = {spec::Role::light_diffuse, 0, "Light.Ld", {}};
  per_term.interface.uniforms.push_back({spec::Role::light_specular, 0, "Light.Ls", {}});
  const scene::SceneState split =
      pass_state(per_term, setups(per_term, 32, 32).at(0), isolated_pass(spec::Term::diffuse));
  EXPECT_EQ(split.lights.at(0).diffuse, glm::vec3(0.7f));
  EXPECT_EQ(split.lights.at(0).specular, glm::vec3(0.0f));
}

}  // namespace
}  // namespace grader::plan
