#include <dlfcn.h>

#include <cmath>

#include <gtest/gtest.h>

#include "engine/engine.h"

namespace grader::engine {
namespace {

scene::Mesh fullscreen_triangle() {
  scene::Mesh mesh;
  mesh.positions = {{-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}};
  mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  mesh.indices = {0, 1, 2};
  return mesh;
}

scene::Mesh lower_left_triangle() {
  scene::Mesh mesh;
  mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
  mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  mesh.indices = {0, 1, 2};
  return mesh;
}

const char* kVertex = R"(#version 330 core
in vec3 aPosition;
in vec3 aNormal;
uniform mat4 uModelViewMatrix;
out vec3 vNormal;
void main() { vNormal = aNormal; gl_Position = uModelViewMatrix * vec4(aPosition, 1.0); })";

const char* kFragment = R"(#version 330 core
in vec3 vNormal;
uniform vec3 uKd;
uniform float uShininess;
out vec4 colour;
void main() { colour = vec4(uKd * vNormal.z, uShininess); })";

// The test shaders' sources, their attributes fed by name.
ProgramSource source(const char* vertex, const char* fragment, const char* output) {
  return {vertex, fragment, output, {"aPosition", -1}, {"aNormal", -1}, {}, {}};
}

// OSMesa is optional, loaded at run time (docs/platform.md section 2): where libOSMesa is not
// installed, its half of these tests skips (tests/e2e/install_test.cpp checks the grader without it).
bool osmesa_installed() {
  static const bool installed = dlopen("libOSMesa.so.8", RTLD_LAZY | RTLD_LOCAL) != nullptr ||
                                dlopen("libOSMesa.so", RTLD_LAZY | RTLD_LOCAL) != nullptr;
  return installed;
}

class EngineTest : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::osmesa && !osmesa_installed())
      GTEST_SKIP() << "libOSMesa is not installed here (Debian package libosmesa6)";
  }
};

TEST_P(EngineTest, FloatValuesOutsideUnitRangeAndNanSurviveReadback) {
  auto engine = Engine::create(GetParam());
  ASSERT_TRUE(engine.has_value()) << format_problem(engine.error());
  ProgramBuild build = (*engine)->build_program(source(kVertex, kFragment, "colour"));
  ASSERT_TRUE(build.linked) << build.vertex_log << build.fragment_log << build.link_log;
  const int mesh = (*engine)->upload_mesh(fullscreen_triangle());
  UniformSet uniforms = {{"uModelViewMatrix", glm::mat4(1.0f)},
                         {"uKd", glm::vec3(2.5f, -0.75f, NAN)},
                         {"uShininess", 1.0f},
                         {"uNotInTheShader", 3.0f}};
  Image image = (*engine)->render(build.id, mesh, uniforms, 16, 8);
  ASSERT_EQ(image.width, 16);
  ASSERT_EQ(image.height, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) {
      EXPECT_TRUE(image.is_covered(x, y));
      EXPECT_FLOAT_EQ(image.channel(x, y, 0), 2.5f);
      EXPECT_FLOAT_EQ(image.channel(x, y, 1), -0.75f);
      EXPECT_TRUE(std::isnan(image.channel(x, y, 2)));
    }
}

// A course whose attributes have other names, or fixed locations: both are fed.
TEST_P(EngineTest, FeedsAttributesByTheirDeclaredNameOrLocation) {
  auto engine = Engine::create(GetParam());
  ASSERT_TRUE(engine.has_value()) << format_problem(engine.error());
  const int mesh = (*engine)->upload_mesh(lower_left_triangle());
  const UniformSet uniforms = {{"uKd", glm::vec3(1.0f)}};
  const char* fragment = R"(#version 330 core
in vec3 vNormal;
uniform vec3 uKd;
out vec4 colour;
void main() { colour = vec4(uKd * vNormal.z, 1.0); })";
  const char* by_name = R"(#version 330 core
in vec3 inNormal;
in vec3 inPosition;
out vec3 vNormal;
void main() { vNormal = inNormal; gl_Position = vec4(inPosition, 1.0); })";
  const char* by_location = R"(#version 330 core
layout(location = 3) in vec3 p;
layout(location = 5) in vec3 n;
out vec3 vNormal;
void main() { vNormal = n; gl_Position = vec4(p, 1.0); })";
  const ProgramSource sources[] = {{by_name, fragment, "", {"inPosition", -1}, {"inNormal", -1}, {}, {}},
                                   {by_location, fragment, "", {"", 3}, {"", 5}, {}, {}},
                                   {by_location, fragment, "", {"", 3}, {"aNormal", -1}, {}, {}}};
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    ProgramBuild build = (*engine)->build_program(sources[i]);
    ASSERT_TRUE(build.linked) << build.vertex_log << build.link_log;
    const Image image = (*engine)->render(build.id, mesh, uniforms, 32, 32);
    EXPECT_TRUE(image.is_covered(1, 30));
    // The normal (0, 0, 1) reached the shader, unless it was never fed.
    EXPECT_FLOAT_EQ(image.channel(1, 30, 0), i == 2 ? 0.0f : 1.0f);
  }
}

// The framework's other attributes: texture coordinates and tangents where the mesh has them,
// by name or location, and the components GL gives a vec4: w = 0 for the normal (a direction),
// w = 1 for the position.
TEST_P(EngineTest, FeedsTextureCoordinatesTangentsAndTheNormalAsADirection) {
  auto engine = Engine::create(GetParam());
  ASSERT_TRUE(engine.has_value()) << format_problem(engine.error());
  scene::Mesh mesh = lower_left_triangle();
  mesh.texcoords = {{0.25f, 0.5f}, {0.25f, 0.5f}, {0.25f, 0.5f}};
  mesh.tangents = {{0, 1, 0, -1}, {0, 1, 0, -1}, {0, 1, 0, -1}};
  const int with = (*engine)->upload_mesh(mesh);
  const int without = (*engine)->upload_mesh(lower_left_triangle());
  const char* vertex = R"(#version 330 core
in vec4 aPosition;
in vec4 aNormal;
layout(location = 7) in vec2 aTexCoord;
in vec4 aTangent;
out vec4 vColour;
void main() {
  vColour = vec4(aTexCoord, aNormal.w + aTangent.y, aPosition.w + aTangent.w);
  gl_Position = vec4(aPosition.xyz, 1.0);
})";
  const char* fragment = R"(#version 330 core
in vec4 vColour;
out vec4 colour;
void main() { colour = vColour; })";
  const ProgramSource program{vertex, fragment, "", {"aPosition", -1}, {"aNormal", -1}, {"", 7}, {"aTangent", -1}};
  const ProgramBuild build = (*engine)->build_program(program);
  ASSERT_TRUE(build.linked) << build.vertex_log << build.link_log;
  const Image fed = (*engine)->render(build.id, with, {}, 32, 32);
  ASSERT_TRUE(fed.is_covered(1, 30));
  EXPECT_FLOAT_EQ(fed.channel(1, 30, 0), 0.25f);
  EXPECT_FLOAT_EQ(fed.channel(1, 30, 1), 0.5f);
  EXPECT_FLOAT_EQ(fed.channel(1, 30, 2), 1.0f);  // normal w 0, tangent y 1
  EXPECT_FLOAT_EQ(fed.channel(1, 30, 3), 0.0f);  // position w 1, handedness -1
  // A mesh without them: GL's (0, 0, 0, 1) for both.
  const Image unfed = (*engine)->render(build.id, without, {}, 32, 32);
  EXPECT_FLOAT_EQ(unfed.channel(1, 30, 0), 0.0f);
  EXPECT_FLOAT_EQ(unfed.channel(1, 30, 1), 0.0f);
  EXPECT_FLOAT_EQ(unfed.channel(1, 30, 2), 0.0f);
  EXPECT_FLOAT_EQ(unfed.channel(1, 30, 3), 2.0f);
}

TEST_P(EngineTest, CoverageMarksOnlyDrawnPixelsWithTopRowFirst) {
  auto engine = Engine::create(GetParam());
  ASSERT_TRUE(engine.has_value()) << format_problem(engine.error());
  ProgramBuild build = (*engine)->build_program(source(kVertex, kFragment, ""));
  ASSERT_TRUE(build.linked);
  const int mesh = (*engine)->upload_mesh(lower_left_triangle());
  UniformSet uniforms = {{"uModelViewMatrix", glm::mat4(1.0f)}, {"uKd", glm::vec3(1.0f)}};
  Image image = (*engine)->render(build.id, mesh, uniforms, 32, 32);
  EXPECT_TRUE(image.is_covered(1, 30));   // bottom left is drawn
  EXPECT_FALSE(image.is_covered(30, 1));  // top right is not
  EXPECT_FLOAT_EQ(image.channel(30, 1, 0), 0.0f);
}

TEST_P(EngineTest, ReportsCompileAndLinkFailuresWithLogs) {
  auto engine = Engine::create(GetParam());
  ASSERT_TRUE(engine.has_value()) << format_problem(engine.error());
  ProgramBuild bad = (*engine)->build_program(source(kVertex, "#version 330 core\nvoid main() { x; }", ""));
  EXPECT_TRUE(bad.vertex_compiled);
  EXPECT_FALSE(bad.fragment_compiled);
  EXPECT_FALSE(bad.linked);
  EXPECT_LT(bad.id, 0);
  EXPECT_NE(bad.fragment_log.find("x"), std::string::npos) << bad.fragment_log;
}

INSTANTIATE_TEST_SUITE_P(Backends, EngineTest, ::testing::Values(Backend::egl, Backend::osmesa),
                         [](const auto& param_info) { return std::string(backend_name(param_info.param)); });

}  // namespace
}  // namespace grader::engine
