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

using spec::Term;

// A task judging `terms` under `model`, whose one light setup is `light`.
spec::Task model_task(std::vector<Term> terms, spec::Model model = {}) {
  spec::Task task;
  for (Term term : terms) task.terms.push_back({term, 1.0, {}});
  task.model = model;
  return task;
}

// A unit sphere 4 in front of the camera, lit by `kind` light at the camera (or travelling away
// from it): the highlight is at the centre.
spec::LightSetup camera_light(spec::LightKind kind = spec::LightKind::directional) {
  spec::Light light;
  light.kind = kind;
  light.direction = {0, 0, -1};  // travels away from the camera: lights the front
  light.position = {0, 0, 4};    // at the camera
  light.ambient = {1, 1, 1};
  light.diffuse = {1, 1, 1};
  light.specular = {1, 1, 1};
  return {"key", {light}, "", {}};
}

spec::Scene sphere_scene() {
  spec::Scene scene;
  scene.material.ka = {0.5f, 0.25f, 0.1f};
  scene.material.kd = {0.8f, 0.4f, 0.2f};
  scene.material.ks = {1.0f, 1.0f, 1.0f};
  scene.material.shininess = 10;
  return scene;
}

scene::SceneState sphere_state(spec::LightKind kind = spec::LightKind::directional,
                               spec::Space space = spec::Space::view) {
  return scene::scene_state(sphere_scene(), camera_light(kind), 1.0f, space);
}

const std::vector<Term> kPhong = {Term::ambient, Term::diffuse, Term::specular};

TEST(Oracle, AmbientIsKaTimesLaWhereTheSphereCovers) {
  const Image image = render(model_task({Term::ambient}), scene::make_sphere(32, 16), sphere_state(), 64, 64);
  std::size_t covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      if (!image.is_covered(x, y)) continue;
      ++covered;
      EXPECT_FLOAT_EQ(image.channel(x, y, 0), 0.5f);
      EXPECT_FLOAT_EQ(image.channel(x, y, 1), 0.25f);
    }
  // A unit sphere 4 away under a 40 degree field of view: radius on screen ~ 64/2 / tan(20deg) / 4 px.
  const double radius = 32.0 / std::tan(20.0 * M_PI / 180.0) / std::sqrt(16.0 - 1.0);
  EXPECT_NEAR(static_cast<double>(covered), M_PI * radius * radius, 0.06 * M_PI * radius * radius);
  EXPECT_FALSE(image.is_covered(0, 0));
}

TEST(Oracle, HeadlightIsKdWhereTheSurfaceFacesTheCamera) {
  spec::Model headlight;
  headlight.headlight = true;
  const Image image =
      render(model_task({Term::diffuse}, headlight), scene::make_sphere(64, 32), sphere_state(), 64, 64);
  // The centre faces the camera: mix(kd/4, kd, 1) = kd. Near the rim, |n.v| falls toward kd/4.
  EXPECT_NEAR(image.channel(32, 32, 0), 0.8f, 0.01f);
  float darkest = 1.0f;
  for (int x = 0; x < 64; ++x)
    if (image.is_covered(x, 32)) darkest = std::min(darkest, image.channel(x, 32, 0));
  EXPECT_LT(darkest, 0.45f);
  EXPECT_GT(darkest, 0.2f - 1e-3f);
}

TEST(Oracle, PhongAddsAHighlightThatDiffuseHasNot) {
  const scene::Mesh sphere = scene::make_sphere(48, 24);
  const Image phong = render(model_task(kPhong), sphere, sphere_state(), 64, 64);
  const Image diffuse = render(model_task({Term::ambient, Term::diffuse}), sphere, sphere_state(), 64, 64);
  // Light and camera on the axis: the highlight is at the centre, r.v = 1, S = ks * ls.
  EXPECT_NEAR(phong.channel(32, 32, 0) - diffuse.channel(32, 32, 0), 1.0f, 0.05f);
}

TEST(Oracle, GouraudInterpolatesVertexColoursAndFlatUsesTheFaceNormal) {
  const scene::Mesh coarse = scene::make_sphere(6, 4);
  spec::Model gouraud_model, flat_model;
  gouraud_model.shading = spec::Shading::vertex;
  flat_model.shading = spec::Shading::face;
  const scene::SceneState state = sphere_state(spec::LightKind::point);
  const Image point = render(model_task(kPhong), coarse, state, 64, 64);
  const Image gouraud = render(model_task(kPhong, gouraud_model), coarse, state, 64, 64);
  const Image flat = render(model_task(kPhong, flat_model), coarse, state, 64, 64);
  float most_different = 0;
  for (std::size_t i = 0; i < point.rgba.size(); ++i) {
    EXPECT_TRUE(std::isfinite(gouraud.rgba[i]) && std::isfinite(flat.rgba[i]));
    most_different = std::max(most_different, std::abs(point.rgba[i] - gouraud.rgba[i]));
  }
  EXPECT_GT(most_different, 0.05f);  // the frequencies differ visibly on a coarse mesh
  // Flat: inside one triangle the normal is constant, so with a directional-like far light
  // neighbouring pixels of a face differ little; at a face edge the colour jumps.
  bool jump = false;
  for (int x = 1; x < 64; ++x)
    if (flat.is_covered(x, 32) && flat.is_covered(x - 1, 32) &&
        std::abs(flat.channel(x, 32, 0) - flat.channel(x - 1, 32, 0)) > 0.05f)
      jump = true;
  EXPECT_TRUE(jump);
}

// The same scene lit in world space (lights as placed, the camera at its eye) and in view space
// renders the same: lighting does not depend on the space it is computed in.
TEST(Oracle, WorldSpaceLightingEqualsViewSpaceLighting) {
  spec::Scene scene = sphere_scene();
  scene.model.rotate_degrees = {20, 35, 0};
  scene.camera.eye = {1.5f, 1.0f, 3.5f};
  spec::LightSetup lights = camera_light(spec::LightKind::point);
  lights.lights[0].position = {2, 3, 1};
  for (spec::Highlight highlight : {spec::Highlight::phong, spec::Highlight::blinn}) {
    spec::Model model;
    model.highlight = highlight;
    const spec::Task task = model_task(kPhong, model);
    const scene::Mesh sphere = scene::make_sphere(32, 16);
    const Image view =
        render(task, sphere, scene::scene_state(scene, lights, 1.0f, spec::Space::view), 48, 48);
    const Image world =
        render(task, sphere, scene::scene_state(scene, lights, 1.0f, spec::Space::world), 48, 48);
    ASSERT_EQ(view.covered, world.covered);
    for (std::size_t i = 0; i < view.rgba.size(); ++i) EXPECT_NEAR(view.rgba[i], world.rgba[i], 1e-4f) << i;
  }
}

// Several lights add up; attenuation divides by c + l d + q d^2.
TEST(Oracle, LightsAddUpAndAttenuationDividesByTheDistancePolynomial) {
  const scene::Mesh sphere = scene::make_sphere(32, 16);
  spec::LightSetup one = camera_light(spec::LightKind::point);
  spec::LightSetup two = one;
  two.lights.push_back(one.lights[0]);
  const spec::Task diffuse = model_task({Term::diffuse});
  const Image single =
      render(diffuse, sphere, scene::scene_state(sphere_scene(), one, 1.0f, spec::Space::view), 32, 32);
  const Image doubled =
      render(diffuse, sphere, scene::scene_state(sphere_scene(), two, 1.0f, spec::Space::view), 32, 32);
  EXPECT_NEAR(doubled.channel(16, 16, 0), 2 * single.channel(16, 16, 0), 1e-5f);
  spec::Model faded;
  faded.attenuation = true;
  spec::LightSetup far = one;
  far.lights[0].attenuation = {1.0f, 0.5f, 0.25f};
  const Image attenuated = render(model_task({Term::diffuse}, faded), sphere,
                                  scene::scene_state(sphere_scene(), far, 1.0f, spec::Space::view), 32, 32);
  // The centre of the sphere's front is 3 from the light: 1 / (1 + 1.5 + 2.25).
  EXPECT_NEAR(attenuated.channel(16, 16, 0), single.channel(16, 16, 0) / 4.75f, 0.01f);
  // The ambient term fades only when the model says so.
  const scene::SceneState far_state = scene::scene_state(sphere_scene(), far, 1.0f, spec::Space::view);
  const Image ambient = render(model_task({Term::ambient}, faded), sphere, far_state, 32, 32);
  faded.ambient_attenuated = true;
  const Image ambient_faded = render(model_task({Term::ambient}, faded), sphere, far_state, 32, 32);
  EXPECT_FLOAT_EQ(ambient.channel(16, 16, 0), 0.5f);
  EXPECT_NEAR(ambient_faded.channel(16, 16, 0), 0.5f / 4.75f, 0.01f);
}

TEST(Oracle, AnUngatedHighlightShowsWhereTheGatedOneDoesNot) {
  // The light behind the sphere: n.l <= 0 on all that is seen, but r.v > 0 near the rim.
  spec::LightSetup behind = camera_light();
  behind.lights[0].direction = {0.3f, 0.0f, 1.0f};
  const scene::Mesh sphere = scene::make_sphere(48, 24);
  spec::Model ungated;
  ungated.highlight_gated = false;
  const scene::SceneState state = scene::scene_state(sphere_scene(), behind, 1.0f, spec::Space::view);
  const Image gated = render(model_task({Term::specular}), sphere, state, 64, 64);
  const Image open = render(model_task({Term::specular}, ungated), sphere, state, 64, 64);
  float gated_most = 0, open_most = 0;
  for (std::size_t i = 0; i < gated.rgba.size(); ++i) {
    gated_most = std::max(gated_most, gated.rgba[i]);
    open_most = std::max(open_most, open.rgba[i]);
  }
  EXPECT_LT(gated_most, 1.0f + 1e-6f);  // alpha only
  EXPECT_GT(open_most, 0.0f);
}

TEST(Oracle, ADegenerateMeshGivesNoNan) {
  scene::Mesh mesh;
  mesh.positions = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.normals = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  mesh.indices = {0, 1, 2, 3, 4, 5, 0, 1, 99};
  for (spec::Shading shading : {spec::Shading::fragment, spec::Shading::vertex, spec::Shading::face})
    for (spec::LightKind kind : {spec::LightKind::directional, spec::LightKind::spot}) {
      spec::Model model;
      model.shading = shading;
      const Image image = render(model_task(kPhong, model), mesh, sphere_state(kind), 32, 32);
      EXPECT_TRUE(image.any_covered());  // the one whole triangle is drawn, and lit
      for (float v : image.rgba) EXPECT_FALSE(std::isnan(v));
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
        } else if constexpr (std::is_same_v<std::decay_t<decltype(v)>, int>) {
          return true;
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
      const UniformSet uniforms = plan::pass_uniforms(*task, setup, pass);
      EXPECT_EQ(non_finite_uniform(uniforms), "");
      const std::optional<Image> image =
          render(*task, meshes[setup.scene], plan::pass_state(*task, setup, pass), size, size);
      EXPECT_GT(std::count(image->covered.begin(), image->covered.end(), 1), 100);  // the object is seen
      EXPECT_EQ(non_finite_pixels(*image), 0u);
      if (pass.kind != plan::PassKind::isolated) continue;
      const spec::JudgedTerm* judged = task->judged(pass.terms.front());
      ASSERT_NE(judged, nullptr);
      const std::vector<scene::SceneState> changed = plan::perturbations(
          *task, plan::pass_state(*task, setup, pass), judged->tolerance.sensitivity_degrees);
      EXPECT_GE(changed.size(), 6u);  // the light, the normals and the view, each two ways
      std::vector<Image> perturbed;
      for (const scene::SceneState& state : changed) {
        EXPECT_EQ(non_finite_uniform(plan::bind(task->interface, state)), "");
        Image other = render(*task, meshes[setup.scene], state, size, size);
        EXPECT_EQ(non_finite_pixels(other), 0u);
        perturbed.push_back(std::move(other));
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

namespace grader::oracle {
namespace {

// The ambient term where the sphere covers, as one value per channel: every covered pixel must
// have it.
glm::vec3 ambient_everywhere(const spec::Model& model, const spec::LightSetup& lights,
                             const spec::Scene& scene) {
  const Image image = render(model_task({Term::ambient}, model), scene::make_sphere(32, 16),
                             scene::scene_state(scene, lights, 1.0f, spec::Space::view), 48, 48);
  EXPECT_TRUE(image.is_covered(24, 24));
  const glm::vec3 centre(image.channel(24, 24, 0), image.channel(24, 24, 1), image.channel(24, 24, 2));
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x)
      if (image.is_covered(x, y)) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.channel(x, y, c), centre[c], 1e-6f) << x << "," << y;
      }
  return centre;
}

void expect_near(const glm::vec3& actual, const glm::vec3& expected) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual[c], expected[c], 1e-6f) << "channel " << c;
}

// [model] ambient = "material": ka (times the object's colour), once, whatever the lights and
// their ambient intensities; per light (the default), ka times the sum of their ambient ones.
TEST(Oracle, AnAmbientOfTheMaterialIsKaOnceAndPerLightTheSumOfTheLights) {
  spec::Scene scene = sphere_scene();  // ka = (0.5, 0.25, 0.1)
  scene.material.colour = {0.8f, 0.5f, 1.0f};
  spec::LightSetup one = camera_light();
  one.lights[0].ambient = {0.6f, 0.6f, 0.6f};
  spec::LightSetup two = one;
  two.lights.push_back(one.lights[0]);
  two.lights[1].ambient = {0.2f, 0.4f, 0.8f};
  two.lights[1].direction = {0.3f, -0.2f, -1.0f};
  const glm::vec3 ka_colour(0.5f * 0.8f, 0.25f * 0.5f, 0.1f * 1.0f);

  spec::Model material;
  material.ambient_per_light = false;
  expect_near(ambient_everywhere(material, one, scene), ka_colour);
  expect_near(ambient_everywhere(material, two, scene), ka_colour);  // two lights do not double it
  spec::LightSetup unlit = one;
  unlit.lights[0].ambient = glm::vec3(0.0f);
  expect_near(ambient_everywhere(material, unlit, scene), ka_colour);

  const spec::Model per_light;
  ASSERT_TRUE(per_light.ambient_per_light);
  expect_near(ambient_everywhere(per_light, one, scene), ka_colour * glm::vec3(0.6f));
  expect_near(ambient_everywhere(per_light, two, scene), ka_colour * glm::vec3(0.8f, 1.0f, 1.4f));
  expect_near(ambient_everywhere(per_light, unlit, scene), glm::vec3(0.0f));
}

// With the diffuse term judged too, ambient = "material" changes only the ambient part.
TEST(Oracle, AnAmbientOfTheMaterialLeavesTheDiffuseTermAsItIs) {
  const spec::Scene scene = sphere_scene();
  spec::LightSetup two = camera_light();
  two.lights.push_back(two.lights[0]);
  const scene::SceneState state = scene::scene_state(scene, two, 1.0f, spec::Space::view);
  const scene::Mesh sphere = scene::make_sphere(32, 16);
  spec::Model material;
  material.ambient_per_light = false;
  const Image once = render(model_task({Term::ambient, Term::diffuse}, material), sphere, state, 32, 32);
  const Image each = render(model_task({Term::ambient, Term::diffuse}), sphere, state, 32, 32);
  const Image diffuse = render(model_task({Term::diffuse}), sphere, state, 32, 32);
  ASSERT_TRUE(once.is_covered(16, 16));
  // Two lights of ambient 1: ka once, or ka twice (blue: ka 0.1).
  EXPECT_NEAR(once.channel(16, 16, 2) - diffuse.channel(16, 16, 2), 0.1f, 1e-5f);
  EXPECT_NEAR(each.channel(16, 16, 2) - diffuse.channel(16, 16, 2), 0.2f, 1e-5f);
}

}  // namespace
}  // namespace grader::oracle
