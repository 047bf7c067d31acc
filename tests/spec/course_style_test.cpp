// The lecture's own style in a task file (docs/tasks.md section 5): an object colour times the
// sum, scalar strengths, a term with no strength of its own, values the reference holds in its
// shader ([interface] constants), a headlight, and several file names per stage. Each wrong use
// is refused at its line.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "grader/problem.h"
#include "plan/plan.h"
#include "spec/task.h"
#include "support/files.h"
#include "support/temp_folder.h"

using grader::support::read_file;

namespace grader::spec {
namespace {

namespace fs = std::filesystem;

class CourseStyle : public grader::support::TempFolderTest {
 protected:
  // A shipped task's file with its reference folder made absolute, edited by `edit`.
  std::string task_text(const std::string& task) {
    std::string text = read_file(fs::path(GRADER_SOURCE_DIR) / "tasks" / task / "task.toml");
    replace(text, "folder = \"../../reference/" + task + "\"",
            "folder = \"" + std::string(GRADER_SOURCE_DIR) + "/reference/" + task + "\"");
    return text;
  }
  static void replace(std::string& text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  // A framework task's text with the ambient strength held in the shader as the slides hold it:
  // a constant (0.1 in every scene) instead of the uniform `ka_line` binds.
  std::string with_ambient_held(const std::string& task, const std::string& constants, const std::string& ka_line) {
    std::string text = task_text(task);
    replace(text, "constants = [" + constants + "]", "constants = [" + constants + ", \"ka\"]");
    replace(text, ka_line, "");
    const auto at = text.find("\"uAmbientStrength\",");
    if (at != std::string::npos) text.erase(at, text.find('"', at + 1) + 2 - at);
    for (const char* ka : {"ka = 0.3,", "ka = 0.15,"})
      while (text.find(ka) != std::string::npos) replace(text, ka, "ka = 0.1,");
    return text;
  }
  static int line_of(const std::string& text, const std::string& needle) {
    const auto at = text.find(needle);
    return at == std::string::npos ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  }
  Result<Task> load(const std::string& text) {
    std::ofstream(dir_ / "task.toml") << text;
    return load_task((dir_ / "task.toml").string());
  }
  // The problem loading `text` gives, formatted with its place.
  std::string problem(const std::string& text) {
    Result<Task> task = load(text);
    EXPECT_FALSE(task.has_value()) << "the task should be refused";
    return task ? std::string() : format_problem(task.error());
  }
};

TEST_F(CourseStyle, TheFrameworkTaskReadsTheLecturesModel) {
  Result<Task> task = load(task_text("framework-phong"));
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(task->vertex_names, (std::vector<std::string>{"framework_vert.glsl", "default_vert.glsl"}));
  EXPECT_EQ(task->vertex_file, "framework_vert.glsl");
  EXPECT_EQ(task->fragment_names.back(), "default_frag.glsl");
  EXPECT_EQ(task->interface.constants, std::vector<Role>{Role::kd});
  EXPECT_TRUE(task->interface.shared_light_colour());
  // No uniform switches the diffuse term off: it is the base of the other terms' renders.
  EXPECT_EQ(unswitched_term(*task), Term::diffuse);
  const Material& m = task->scenes.front().material;
  EXPECT_EQ(m.ka, glm::vec3(0.1f));  // one number, a grey
  EXPECT_EQ(m.kd, glm::vec3(1.0f));
  EXPECT_EQ(m.colour, glm::vec3(0.6f, 0.35f, 0.2f));
  EXPECT_FALSE(task->model.highlight_gated);
  // The ambient render holds the diffuse term too and is judged less its render; the diffuse
  // render, the full and the dark ones are judged as they are.
  const std::optional<plan::Pass> base = plan::base_pass(*task, plan::isolated_pass(Term::ambient));
  ASSERT_TRUE(base.has_value());
  EXPECT_EQ(base->name, "diffuse");
  EXPECT_FALSE(plan::base_pass(*task, plan::isolated_pass(Term::diffuse)));
  EXPECT_FALSE(plan::base_pass(*task, plan::full_pass()));
  EXPECT_FALSE(plan::base_pass(*task, plan::dark_pass()));
  EXPECT_EQ(plan::base_pass(*task, plan::pair_pass(Term::ambient, Term::specular))->name, "diffuse");
  // The dark pass puts out the object's colour and the light's, the only switches of that term.
  const std::vector<plan::Setup> setups = plan::setups(*task, 32, 32);
  const scene::SceneState dark = plan::pass_state(*task, setups.front(), plan::dark_pass());
  EXPECT_EQ(dark.material.colour, glm::vec3(0.0f));
  EXPECT_EQ(dark.lights.front().diffuse, glm::vec3(0.0f));
  const scene::SceneState ambient = plan::pass_state(*task, setups.front(), plan::isolated_pass(Term::ambient));
  EXPECT_EQ(ambient.material.kd, glm::vec3(1.0f));  // held in the shader: never switched
  EXPECT_EQ(ambient.material.ks, glm::vec3(0.0f));
}

TEST_F(CourseStyle, AHeadlightSitsAtTheCameraAndHasNoPlace) {
  std::string text = task_text("framework-headlight");
  Result<Task> task = load(text);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(task->lights.front().lights.front().kind, LightKind::headlight);
  EXPECT_TRUE(task->interface.constant(Role::light_colour));
  EXPECT_TRUE(task->interface.shared_light_colour());
  const std::vector<plan::Setup> setups = plan::setups(*task, 32, 32);
  for (const plan::Setup& setup : setups) EXPECT_EQ(setup.state.lights.front().position, glm::vec3(0.0f));
  replace(text, "type = \"headlight\"", "type = \"headlight\"\nposition = [1.0, 2.0, 3.0]");
  const std::string why = problem(text);
  EXPECT_NE(why.find(":" + std::to_string(line_of(text, "position = [1.0")) + ":"), std::string::npos) << why;
  EXPECT_NE(why.find("a headlight sits at the camera: it has no position"), std::string::npos) << why;
}

TEST_F(CourseStyle, ARoleTheModelNeedsIsAUniformOrAConstant) {
  std::string text = task_text("framework-phong");
  replace(text, "constants = [\"kd\"]", "");
  const std::string why = problem(text);
  EXPECT_NE(why.find("needs 'kd'"), std::string::npos) << why;
  EXPECT_NE(why.find("[interface] constants"), std::string::npos) << why;
}

// The slides hold the ambient strength in the shader as well: two terms no uniform switches off,
// told apart by moving the light (docs/judging.md section 13).
TEST_F(CourseStyle, TwoHeldTermsAreToldApartByMovingTheLight) {
  Result<Task> task = load(with_ambient_held("framework-phong", "\"kd\"", "ka              = \"uAmbientStrength\""));
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(unswitched_terms(*task), (std::vector<Term>{Term::ambient, Term::diffuse}));
  EXPECT_EQ(unswitched_term(*task), Term::diffuse);  // what is left of their render
  const std::optional<plan::Pass> held = plan::held_pass(*task);
  ASSERT_TRUE(held.has_value());
  EXPECT_EQ(held->name, "held");
  // The specular render is judged less the held render; the ambient and diffuse renders are
  // parts of it, the ambient one keeping the light no uniform controls.
  EXPECT_EQ(plan::base_pass(*task, plan::isolated_pass(Term::specular))->name, "held");
  EXPECT_FALSE(plan::base_pass(*task, plan::isolated_pass(Term::ambient)));
  EXPECT_EQ(plan::held_parts(*task, plan::isolated_pass(Term::ambient)), std::vector<Term>{Term::ambient});
  EXPECT_EQ(plan::held_parts(*task, plan::pair_pass(Term::diffuse, Term::specular)), std::vector<Term>{Term::diffuse});
  EXPECT_TRUE(plan::held_parts(*task, plan::pair_pass(Term::ambient, Term::diffuse)).empty());  // the held render
  EXPECT_TRUE(plan::keeps_dark_light(*task, plan::isolated_pass(Term::ambient)));
  EXPECT_FALSE(plan::keeps_dark_light(*task, plan::isolated_pass(Term::diffuse)));
  EXPECT_FALSE(plan::keeps_dark_light(*task, plan::isolated_pass(Term::specular)));
  // Sixteen light probes, eight across the view and eight from behind it; seventeen eye probes
  // that keep every point's pixel, eight of them 45 degrees from the eye, one behind.
  const plan::Setup setup = plan::setups(*task, 32, 32).front();
  const std::vector<scene::SceneState> lights = plan::light_probes(setup.state);
  ASSERT_EQ(lights.size(), 16u);
  const glm::vec3 to_eye = glm::normalize(-glm::vec3(setup.state.model_view[3]));
  for (std::size_t p = 0; p < lights.size(); ++p)  // the direction the light travels
    EXPECT_NEAR(glm::dot(lights[p].lights.front().direction, to_eye), p < 8 ? 0.0f : std::sqrt(0.5f), 1e-5f);
  const std::vector<scene::SceneState> eyes = plan::view_probes(setup.state);
  ASSERT_EQ(eyes.size(), 17u);
  const std::vector<glm::vec3> where = plan::view_probe_eyes(setup.state);
  ASSERT_EQ(where.size(), 17u);
  const glm::vec3 centre(setup.state.model_view[3]);
  for (std::size_t e = 0; e < where.size(); ++e)
    EXPECT_NEAR(glm::dot(glm::normalize(where[e] - centre), to_eye), e < 8 ? 0.0f : e < 16 ? std::sqrt(0.5f) : -1.0f, 1e-5f);
  const glm::vec4 point(0.3f, -0.2f, 0.5f, 1.0f);
  const glm::vec4 clip = setup.state.projection * setup.state.model_view * point;
  for (const scene::SceneState& probe : eyes) {
    const glm::vec4 moved = probe.projection * probe.model_view * point;
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(moved[c], clip[c], 1e-4f);
    EXPECT_GT(glm::length(glm::vec3(probe.model_view * point) - glm::vec3(setup.state.model_view * point)), 1.0f);
  }
}

TEST_F(CourseStyle, HeldTermsThatCannotBeToldApartAreRefused) {
  // A headlight cannot be moved, so a held ambient strength cannot be taken out of the render.
  const std::string why = problem(
      with_ambient_held("framework-headlight", "\"kd\", \"light_colour\"", "ka            = \"uAmbientStrength\""));
  EXPECT_NE(why.find("no uniform switches off the ambient and the diffuse terms"), std::string::npos) << why;
  EXPECT_NE(why.find("is a headlight, which cannot be moved to take out the ambient term"), std::string::npos) << why;
}

// Strengths each student picks are constants of the shader whose value is the student's; only a
// strength (one factor is fitted) or the exponent can be free.
TEST_F(CourseStyle, AFreeStrengthIsAConstantAndOnlyAStrengthIsFree) {
  const std::string held = with_ambient_held("framework-phong", "\"kd\"", "ka              = \"uAmbientStrength\"");
  std::string text = held;
  replace(text, "constants = [\"kd\", \"ka\"]", "constants = [\"kd\", \"ka\"]\nfree = [\"ka\"]");
  Result<Task> task = load(text);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(task->interface.free, std::vector<Role>{Role::ka});
  for (const auto& [free, expected] : std::vector<std::pair<std::string, std::string>>{
           {"[\"object_colour\"]", "'object_colour' cannot be free: a strength (ka, kd, ks or ke) or the exponent"},
           {"[\"shininess\"]", "'shininess' must be among [interface] constants too"},
           {"[\"ks\"]", "'ks' must be among [interface] constants too"},
           {"[\"ka\", \"ka\"]", "'ka' is listed twice"},
           {"[\"kaa\"]", "unknown role 'kaa' in interface.free"}}) {
    text = held;
    replace(text, "constants = [\"kd\", \"ka\"]", "constants = [\"kd\", \"ka\"]\nfree = " + free);
    const std::string why = problem(text);
    EXPECT_NE(why.find(expected), std::string::npos) << why;
    EXPECT_NE(why.find("task.toml:" + std::to_string(line_of(text, "free = ")) + ":"), std::string::npos) << why;
  }
}

TEST_F(CourseStyle, AConstantHasOneValueInEveryScene) {
  std::string text = task_text("framework-phong");
  replace(text, "ka = 0.3, kd = 1.0,", "ka = 0.3, kd = 0.9,");
  const std::string why = problem(text);
  EXPECT_NE(why.find("scene 'torus' gives kd another value than scene 'sphere'"), std::string::npos) << why;
}

TEST_F(CourseStyle, AConstantIsARoleOfTheMaterialOrTheLightNotAUniformToo) {
  for (const auto& [constants, expected] :
       std::vector<std::pair<std::string, std::string>>{
           {"[\"kd\", \"model_view\"]", "'model_view' cannot be a constant of the shader"},
           {"[\"kd\", \"ks\"]", "'ks' is in [interface.uniforms] already"},
           {"[\"kd\", \"kd\"]", "'kd' is listed twice"},
           {"[\"kd\", \"kdd\"]", "unknown role 'kdd'"}}) {
    std::string text = task_text("framework-phong");
    replace(text, "constants = [\"kd\"]", "constants = " + constants);
    const std::string why = problem(text);
    EXPECT_NE(why.find(":" + std::to_string(line_of(text, "constants = ")) + ":"), std::string::npos) << why;
    EXPECT_NE(why.find(expected), std::string::npos) << why;
  }
}

TEST_F(CourseStyle, FileNamesArePlainDistinctAndNamedOnce) {
  for (const auto& [files, expected] : std::vector<std::pair<std::string, std::string>>{
           {"vertex = [\"a.glsl\", \"a.glsl\"]\nfragment = \"b.glsl\"", "'a.glsl' is named twice"},
           {"vertex = [\"a.glsl\", \"b.glsl\"]\nfragment = [\"b.glsl\"]", "'b.glsl' is both"},
           {"vertex = [\"a.glsl\", \"x/b.glsl\"]\nfragment = \"c.glsl\"", "plain names"},
           {"vertex = []\nfragment = \"c.glsl\"", "at least one file"}}) {
    std::string text = task_text("framework-phong");
    replace(text, "vertex = [\"framework_vert.glsl\", \"default_vert.glsl\"]\nfragment = [\"framework_frag.glsl\", \"default_frag.glsl\"]", files);
    const std::string why = problem(text);
    EXPECT_NE(why.find(expected), std::string::npos) << why;
  }
}

}  // namespace
}  // namespace grader::spec

namespace grader::spec {
namespace {

// A fall-off the reference writes as 1 / r^2 is three constants of the shader: the attenuation
// roles need no uniform then, and every light must give the same fall-off.
TEST_F(CourseStyle, AFallOffHeldInTheShaderIsAConstantOfEveryLight) {
  std::string text = task_text("framework-phong");
  replace(text, "constants = [\"kd\"]",
          "constants = [\"kd\", \"attenuation_constant\", \"attenuation_linear\", \"attenuation_quadratic\"]");
  replace(text, "light_direction = \"uLightDirection\"    # view space, the way the light travels",
          "light_direction = \"uLightDirection\"\nlight_position = \"uLightPosition\"");
  replace(text, "highlight_gated = false", "highlight_gated = false\nattenuation = true");
  replace(text, "[lights.key]\ntype = \"directional\"\ndescription = \"from the upper right, in front of the object\"\ndirection = [-1.0, -0.8, -1.0]",
          "[lights.key]\ntype = \"point\"\ndescription = \"a lamp near the object\"\nposition = [2.0, 2.0, 2.0]\nattenuation = [0.0001, 0.0, 1.0]");
  Result<Task> task = load(text);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_TRUE(task->interface.constant(Role::attenuation_quadratic));
  // Another light with another fall-off cannot be the same constant.
  replace(text, "[lights.coloured]\ntype = \"directional\"\ndescription = \"a bluish light from the left\"\ndirection = [0.9, -0.4, -0.7]",
          "[lights.coloured]\ntype = \"point\"\ndescription = \"a lamp to the left\"\nposition = [-3.0, 0.0, 0.0]\nattenuation = [1.0, 0.0, 0.0]");
  const std::string why = problem(text);
  EXPECT_NE(why.find("gives attenuation_constant another value than the first light"), std::string::npos) << why;
}

}  // namespace
}  // namespace grader::spec
