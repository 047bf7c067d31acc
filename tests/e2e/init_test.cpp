// `grader init` as an instructor runs it: reference shaders in, a task folder out whose roles are
// guessed, whose model the CPU oracle chose, and which verifies on the first try; and the
// forms a textbook or a WebGL course writes (a model-view-projection matrix, a vec4 light
// position, La beside L, #version 410 core and 300 es).
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "command.h"
#include "support/files.h"
#include "support/temp_folder.h"

using grader::support::read_file;

namespace grader::testing {
namespace {

namespace fs = std::filesystem;

const std::string kSource = GRADER_SOURCE_DIR;

class Init : public support::TempFolderTest {
 protected:
  CommandResult init(const std::string& vertex, const std::string& fragment, const std::string& extra = "") {
    return run_grader("init --vert " + vertex + " --frag " + fragment + " --out " + (dir_ / "task").string() +
                      " " + extra);
  }
  std::string task_text() const { return read_file(dir_ / "task" / "task.toml"); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }
};

TEST_F(Init, AShippedReferenceGivesATaskThatVerifiesWithItsModel) {
  const CommandResult r =
      init(kSource + "/reference/phong/phong_vert.glsl", kSource + "/reference/phong/phong_frag.glsl", "--name phong");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("chosen: view space, ambient + diffuse + specular, Phong highlight gated by n.l > 0, "
                          "per fragment: agrees in all"),
            std::string::npos)
      << r.output;
  const std::string text = task_text();
  EXPECT_NE(text.find("kd = \"uKd\"   # guessed: a material's diffuse (vec3)"), std::string::npos) << text;
  EXPECT_NE(text.find("light_direction = [\"uLightDirection\"]"), std::string::npos) << text;
  EXPECT_NE(text.find("highlight_gated = true"), std::string::npos) << text;
  // The battery: a mesh far from its own origin, and hard cases marked as such.
  EXPECT_NE(text.find("offset = [40.0, -25.0, 30.0]"), std::string::npos) << text;
  EXPECT_NE(text.find("name = \"sharp-highlight\"\ndescription = \"a sphere with a small, sharp highlight, a hard "
                      "case\"\nhard = true"),
            std::string::npos)
      << text;
  EXPECT_TRUE(fs::exists(dir_ / "task" / "reference" / "phong_frag.glsl"));
  // What init says, verify says again from the folder alone.
  fs::create_directories(dir_ / "no-samples");
  const CommandResult v = run_grader("verify " + (dir_ / "task").string() + " --no-cache --samples " +
                                     (dir_ / "no-samples").string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
}

// The slides' highlight on the unlit side, the framework's stock names, scalar strengths and a
// diffuse term with no strength of its own.
TEST_F(Init, TheCourseFrameworkGetsItsUngatedHighlightAndItsHeldDiffuseTerm) {
  const CommandResult r = init(kSource + "/reference/framework-phong/framework_vert.glsl",
                               kSource + "/reference/framework-phong/framework_frag.glsl");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = task_text();
  EXPECT_NE(text.find("highlight_gated = false"), std::string::npos) << text;
  EXPECT_NE(text.find("constants = [\"kd\"]"), std::string::npos) << text;
  EXPECT_NE(text.find("ka = \"uAmbientStrength\""), std::string::npos) << text;
  EXPECT_NE(text.find("object_colour = \"uColor\""), std::string::npos) << text;
  EXPECT_NE(text.find("texcoord = \"aTexCoord\""), std::string::npos) << text;
  EXPECT_NE(text.find("output = \"fb_color\""), std::string::npos) << text;
}

TEST_F(Init, AWorldSpaceCourseWithTwoLightsGetsItsSlotsAndAttenuation) {
  const std::string course = kSource + "/tests/data/course-world/reference/";
  const CommandResult r = init(course + "lit.vert", course + "lit.frag", "--name course-world");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = task_text();
  EXPECT_NE(text.find("space = \"world\""), std::string::npos) << text;
  EXPECT_NE(text.find("light_position = [\"uLamp.position\", \"\"]"), std::string::npos) << text;
  EXPECT_NE(text.find("light_direction = [\"\", \"uSun.direction\"]"), std::string::npos) << text;
  EXPECT_NE(text.find("highlight = \"blinn\""), std::string::npos) << text;
  EXPECT_NE(text.find("attenuation = true"), std::string::npos) << text;
  EXPECT_NE(text.find("camera_position = \"uEye\""), std::string::npos) << text;
}

// The textbook's forms: MVP beside the model-view matrix, a vec4 light position whose w the
// setup sets, La beside L, #version 410 core.
TEST_F(Init, TheTextbooksInterfaceIsReadAsItIsWritten) {
  write("ads.vert", R"(#version 410 core
layout (location = 0) in vec3 VertexPosition;
layout (location = 1) in vec3 VertexNormal;
out vec3 Position;
out vec3 Normal;
uniform mat4 ModelViewMatrix;
uniform mat3 NormalMatrix;
uniform mat4 MVP;
void main() {
  Normal = normalize(NormalMatrix * VertexNormal);
  Position = (ModelViewMatrix * vec4(VertexPosition, 1.0)).xyz;
  gl_Position = MVP * vec4(VertexPosition, 1.0);
}
)");
  write("ads.frag", R"(#version 410 core
in vec3 Position;
in vec3 Normal;
uniform struct LightInfo { vec4 Position; vec3 La; vec3 L; } Light;
uniform struct MaterialInfo { vec3 Ka; vec3 Kd; vec3 Ks; float Shininess; } Material;
layout (location = 0) out vec4 FragColor;
void main() {
  vec3 n = normalize(Normal);
  vec3 s = Light.Position.w == 0.0 ? normalize(Light.Position.xyz) : normalize(Light.Position.xyz - Position);
  float sDotN = max(dot(s, n), 0.0);
  vec3 spec = vec3(0.0);
  if (sDotN > 0.0) spec = Material.Ks * pow(max(dot(reflect(-s, n), normalize(-Position)), 0.0), Material.Shininess);
  FragColor = vec4(Light.La * Material.Ka + Light.L * (Material.Kd * sDotN + spec), 1.0);
}
)");
  const CommandResult r = init((dir_ / "ads.vert").string(), (dir_ / "ads.frag").string(), "--name textbook");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = task_text();
  EXPECT_NE(text.find("glsl = \"410 core\""), std::string::npos) << text;
  EXPECT_NE(text.find("model_view_projection = \"MVP\""), std::string::npos) << text;
  EXPECT_NE(text.find("light_position = [\"Light.Position\"]"), std::string::npos) << text;
  EXPECT_NE(text.find("light_intensity = [\"Light.L\"]"), std::string::npos) << text;
  // The same uniform carries a point light and a directional one.
  EXPECT_NE(text.find("[lights.sun]\ntype = \"directional\""), std::string::npos) << text;
  EXPECT_NE(text.find("[lights.key]\ntype = \"point\""), std::string::npos) << text;
  EXPECT_NE(text.find("intensity = ["), std::string::npos) << text;
}

// WebGL2: #version 300 es with a precision qualifier, world-space lighting, no ambient term, a
// normal matrix declared as a mat4, a vec4 position attribute.
TEST_F(Init, AWebGL2CourseCompilesAsGLSLES) {
  write("lit_vert.glsl", R"(#version 300 es
in vec4 a_position;
in vec3 a_normal;
uniform mat4 u_worldViewProjection;
uniform mat4 u_world;
uniform mat4 u_worldInverseTranspose;
uniform vec3 u_lightWorldPosition;
uniform vec3 u_viewWorldPosition;
out vec3 v_normal;
out vec3 v_toLight;
out vec3 v_toView;
void main() {
  gl_Position = u_worldViewProjection * a_position;
  v_normal = mat3(u_worldInverseTranspose) * a_normal;
  vec3 p = (u_world * a_position).xyz;
  v_toLight = u_lightWorldPosition - p;
  v_toView = u_viewWorldPosition - p;
}
)");
  write("lit_frag.glsl", R"(#version 300 es
precision mediump float;
in vec3 v_normal;
in vec3 v_toLight;
in vec3 v_toView;
uniform vec4 u_color;
uniform float u_shininess;
uniform float u_specularStrength;
uniform vec3 u_lightColor;
out vec4 outColor;
void main() {
  vec3 n = normalize(v_normal);
  vec3 l = normalize(v_toLight);
  vec3 h = normalize(l + normalize(v_toView));
  float light = max(dot(n, l), 0.0);
  float specular = light > 0.0 ? u_specularStrength * pow(max(dot(n, h), 0.0), u_shininess) : 0.0;
  outColor = vec4(u_color.rgb * (light + specular) * u_lightColor, 1.0);
}
)");
  const CommandResult r = init((dir_ / "lit_vert.glsl").string(), (dir_ / "lit_frag.glsl").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = task_text();
  EXPECT_NE(text.find("glsl = \"300 es\""), std::string::npos) << text;
  EXPECT_NE(text.find("space = \"world\""), std::string::npos) << text;
  EXPECT_NE(text.find("normal_matrix = \"u_worldInverseTranspose\""), std::string::npos) << text;
  EXPECT_EQ(text.find("[terms.ambient]"), std::string::npos) << text;
  EXPECT_NE(text.find("highlight = \"blinn\""), std::string::npos) << text;
}

// A homework framework: vec4 material colours, the material's ambient added once (`ambient +
// emission + the lights`), light arrays with a count uniform, positions as vec4 (w per light),
// a switch, and an ungated Blinn-Phong highlight.
TEST_F(Init, AHomeworkFrameworksLightArraysAndCountAreGuessedAndItsAmbientIsTheMaterials) {
  write("hw_vert.glsl", R"(#version 330 core
layout (location = 0) in vec3 position;
layout (location = 1) in vec3 normal;
uniform mat4 projection;
uniform mat4 modelview;
out vec4 myvertex;
out vec3 mynormal;
void main() {
  gl_Position = projection * modelview * vec4(position, 1.0);
  myvertex = vec4(position, 1.0);
  mynormal = normal;
}
)");
  write("hw_frag.glsl", R"(#version 330 core
in vec4 myvertex;
in vec3 mynormal;
out vec4 fragColor;
uniform mat4 modelview;
uniform bool enablelighting;
uniform int numused;
uniform vec4 lightposn[10];
uniform vec4 lightcolor[10];
uniform vec4 ambient;
uniform vec4 diffuse;
uniform vec4 specular;
uniform vec4 emission;
uniform float shininess;
vec4 ComputeLight(vec3 direction, vec4 lightcolor, vec3 normal, vec3 halfvec) {
  vec4 lambert = diffuse * lightcolor * max(dot(normal, direction), 0.0);
  vec4 phong = specular * lightcolor * pow(max(dot(normal, halfvec), 0.0), shininess);
  return lambert + phong;
}
void main() {
  if (!enablelighting) { fragColor = vec4(1.0, 0.0, 1.0, 1.0); return; }
  vec4 finalcolor = ambient + emission;
  vec4 p4 = modelview * myvertex;
  vec3 mypos = p4.xyz / p4.w;
  vec3 eyedirn = normalize(-mypos);
  vec3 n = normalize(mat3(transpose(inverse(modelview))) * mynormal);
  for (int i = 0; i < numused; i++) {
    vec3 direction = lightposn[i].w == 0.0 ? normalize(lightposn[i].xyz)
                                           : normalize(lightposn[i].xyz / lightposn[i].w - mypos);
    finalcolor += ComputeLight(direction, lightcolor[i], n, normalize(direction + eyedirn));
  }
  fragColor = vec4(finalcolor.rgb, 1.0);
}
)");
  const CommandResult r = init((dir_ / "hw_vert.glsl").string(), (dir_ / "hw_frag.glsl").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = task_text();
  EXPECT_NE(text.find("light_position = [\"lightposn[0]\", \"lightposn[1]\"]"), std::string::npos) << text;
  EXPECT_NE(text.find("light_colour = [\"lightcolor[0]\", \"lightcolor[1]\"]"), std::string::npos) << text;
  EXPECT_NE(text.find("light_count = \"numused\""), std::string::npos) << text;
  EXPECT_NE(text.find("enablelighting = true"), std::string::npos) << text;
  EXPECT_NE(text.find("ambient = \"material\""), std::string::npos) << text;
  EXPECT_NE(text.find("highlight_gated = false"), std::string::npos) << text;
  EXPECT_NE(text.find("[terms.emission]"), std::string::npos) << text;
}

// A view-projection matrix beside the model matrix, and a framework that feeds texture
// coordinates and tangents (a cloth simulator's shaders).
TEST_F(Init, AViewProjectionBesideTheModelMatrixPlacesTheObject) {
  write("cloth_vert.glsl", R"(#version 330 core
in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;
in vec4 in_tangent;
uniform mat4 u_model;
uniform mat4 u_view_projection;
out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
void main() {
  vec4 world = u_model * vec4(in_position, 1.0);
  v_position = world.xyz;
  v_normal = mat3(u_model) * in_normal + 0.0 * in_tangent.xyz;
  v_uv = in_uv;
  gl_Position = u_view_projection * world;
}
)");
  write("cloth_frag.glsl", R"(#version 330 core
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
uniform vec3 u_light_pos;
uniform vec3 u_light_intensity;
uniform vec3 u_color;
out vec4 out_color;
void main() {
  vec3 l = normalize(u_light_pos - v_position);
  out_color = vec4(u_color * u_light_intensity * max(dot(normalize(v_normal), l), 0.0) + 0.0 * vec3(v_uv, 0.0), 1.0);
}
)");
  const CommandResult r = init((dir_ / "cloth_vert.glsl").string(), (dir_ / "cloth_frag.glsl").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = task_text();
  EXPECT_NE(text.find("view_projection = \"u_view_projection\""), std::string::npos) << text;
  EXPECT_NE(text.find("model = \"u_model\""), std::string::npos) << text;
  EXPECT_NE(text.find("texcoord = \"in_uv\""), std::string::npos) << text;
  EXPECT_NE(text.find("tangent = \"in_tangent\""), std::string::npos) << text;
  EXPECT_NE(text.find("space = \"world\""), std::string::npos) << text;
}

TEST_F(Init, WhatCannotBeGuessedIsSaidAtItsPlaceAndNothingIsOverwritten) {
  write("v.glsl", R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uProjectionMatrix;
uniform mat4 uModelViewMatrix;
uniform vec3 uWobble;
out vec3 vNormal;
void main() { vNormal = aNormal + uWobble; gl_Position = uProjectionMatrix * uModelViewMatrix * vec4(aPosition, 1.0); }
)");
  write("f.glsl", R"(#version 330 core
in vec3 vNormal;
uniform vec3 uKa;
uniform vec3 uLightAmbient;
out vec4 fragColor;
void main() { fragColor = vec4(uKa * uLightAmbient + 0.0 * vNormal, 1.0); }
)");
  const CommandResult r = init((dir_ / "v.glsl").string(), (dir_ / "f.glsl").string());
  EXPECT_NE(task_text().find("# could not guess: 'uWobble' (vec3)"), std::string::npos) << task_text();
  EXPECT_NE(r.output.find("uWobble (vec3): could not guess"), std::string::npos) << r.output;
  // A second init into the same folder refuses, and leaves the first task as it was.
  const std::string before = task_text();
  const CommandResult again = init((dir_ / "v.glsl").string(), (dir_ / "f.glsl").string());
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("exists and is not empty"), std::string::npos) << again.output;
  EXPECT_EQ(task_text(), before);
}

TEST_F(Init, ShadersThatDoNotCompileAreAnErrorNamingTheLine) {
  write("v.glsl", "#version 330 core\nin vec3 aPosition;\nvoid main() { gl_Position = vec4(aPosition, 1.0) }\n");
  write("f.glsl", "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n");
  const CommandResult r = init((dir_ / "v.glsl").string(), (dir_ / "f.glsl").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("v.glsl:3"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "task"));
}

}  // namespace
}  // namespace grader::testing

namespace grader::testing {
namespace {

// A task whose [model] is wrong for its reference: verify names the key, and check and grade
// warn before grading with it.
class WrongModel : public support::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    fs::create_directories(dir_ / "task");
    fs::create_directories(dir_ / "no-samples");
    std::string text = read_file(kSource + "/tasks/point/task.toml");
    const auto replace = [&](const std::string& from, const std::string& to) {
      const auto at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    };
    replace("folder = \"../../reference/point\"", "folder = \"" + kSource + "/reference/point\"");
    replace("highlight_gated = true", "highlight_gated = false");
    // Its meshes are the shipped ones.
    for (std::size_t at; (at = text.find("\"../meshes/")) != std::string::npos;)
      text.replace(at, 11, "\"" + kSource + "/tasks/meshes/");
    std::ofstream(dir_ / "task" / "task.toml") << text;
  }
};

TEST_F(WrongModel, VerifyNamesTheKeyUnderWhichTheReferenceAgrees) {
  const CommandResult r = run_grader("verify " + (dir_ / "task").string() + " --no-cache --samples " +
                                     (dir_ / "no-samples").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the reference agrees with the CPU oracle in every setup with [model] highlight_gated = "
                          "true: check that key"),
            std::string::npos)
      << r.output;
}

// The warning is a function of the task's files, kept in the render cache beside the renders
// (a fresh check does not fit the model again): kept, it is given again; with the task mended, the
// kept one is not (its key is the task's files).
TEST_F(WrongModel, TheWarningIsKeptInTheRenderCacheAndGoesWhenTheTaskIsMended) {
  const std::string sample = kSource + "/submissions/point/correct-manual-reflect-clamp";
  const std::string cache = (dir_ / "cache").string();
  const std::string check = "check " + (dir_ / "task").string() + " " + sample + " --cache " + cache;
  const std::string warning = "grader: warning: the task's reference disagrees";
  const CommandResult first = run_grader(check);
  EXPECT_NE(first.output.find(warning), std::string::npos) << first.output;
  std::size_t texts = 0;
  for (const auto& entry : fs::recursive_directory_iterator(cache))
    texts += entry.path().extension() == ".text";
  EXPECT_EQ(texts, 1u);
  const CommandResult again = run_grader(check);
  EXPECT_NE(again.output.find(warning), std::string::npos) << again.output;
  std::string text = read_file((dir_ / "task" / "task.toml").string());
  text.replace(text.find("highlight_gated = false"), 23, "highlight_gated = true");
  std::ofstream(dir_ / "task" / "task.toml") << text;
  const CommandResult mended = run_grader(check);
  EXPECT_EQ(mended.output.find(warning), std::string::npos) << mended.output;
}

TEST_F(WrongModel, CheckAndGradeWarnBeforeGradingWithIt) {
  const std::string sample = kSource + "/submissions/point/correct-manual-reflect-clamp";
  ASSERT_TRUE(fs::exists(sample)) << sample;
  const CommandResult check = run_grader("check " + (dir_ / "task").string() + " " + sample + " --no-cache");
  EXPECT_NE(check.output.find("grader: warning: the task's reference disagrees with the CPU evaluation of its own "
                              "[model]"),
            std::string::npos)
      << check.output;
  EXPECT_NE(check.output.find("run `grader verify"), std::string::npos) << check.output;
  fs::create_directories(dir_ / "class" / "ada");
  fs::copy(sample, dir_ / "class" / "ada", fs::copy_options::recursive);
  const CommandResult grade = run_grader("grade " + (dir_ / "task").string() + " " + (dir_ / "class").string() +
                                         " --out " + (dir_ / "out").string() + " --no-cache --no-html");
  EXPECT_NE(grade.output.find("grader: warning: the task's reference disagrees"), std::string::npos) << grade.output;
  // A task whose reference agrees says nothing of the kind.
  const CommandResult right = run_grader("check point " + sample + " --no-cache");
  EXPECT_EQ(right.output.find("warning: the task's reference"), std::string::npos) << right.output;
}

}  // namespace
}  // namespace grader::testing

namespace grader::testing {
namespace {

// A world-space course declared as lighting in view space: verify says which space fits.
TEST(WrongSpace, VerifyNamesTheSpaceUnderWhichTheReferenceAgrees) {
  support::ScopedTestFolder dir;
  fs::create_directories(dir.path() / "task");
  fs::create_directories(dir.path() / "no-samples");
  const std::string course = kSource + "/tests/data/course-world";
  std::string text = read_file(course + "/task.toml");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("folder = \"reference\"", "folder = \"" + course + "/reference\"");
  replace("space = \"world\"", "space = \"view\"");
  std::ofstream(dir.path() / "task" / "task.toml") << text;
  const CommandResult r = run_grader("verify " + (dir.path() / "task").string() + " --no-cache --samples " +
                                     (dir.path() / "no-samples").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the reference agrees with the CPU oracle in every setup when it lights in world space: "
                          "check [interface] space"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace grader::testing
