// Tests for init/guess: the role of each reflected uniform and attribute guessed from its name,
// its type and where it sits, across the spellings real courses use (the shipped tasks,
// LearnOpenGL, the OpenGL 4 Shading Language Cookbook, WebGL tutorials, a homework framework, a
// cloth simulator), and the words a name is split into.
#include "init/guess.h"

#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace grader::init {
namespace {

using spec::Attribute;
using spec::Role;

// A reflection built by hand: the uniforms (name, type, array size), the vertex inputs and the
// fragment outputs, as frontend::analyze would give them.
struct Uniform {
  std::string name;
  std::string type;
  int array_size = 1;
};

frontend::Analysis reflected(const std::vector<Uniform>& uniforms,
                             const std::vector<std::string>& attributes = {},
                             const std::vector<std::string>& outputs = {}) {
  frontend::Analysis a;
  a.vertex_compiled = a.fragment_compiled = a.linked = true;
  for (const Uniform& u : uniforms)
    a.uniforms.push_back(frontend::Variable{u.name, u.type, -1, u.array_size});
  for (const std::string& name : attributes) a.attributes.push_back(frontend::Variable{name, "vec3", -1, 1});
  for (const std::string& name : outputs) a.outputs.push_back(frontend::Variable{name, "vec4", -1, 1});
  return a;
}

const UniformGuess* named(const Guesses& g, const std::string& name) {
  for (const UniformGuess& u : g.uniforms)
    if (u.name == name) return &u;
  return nullptr;
}

// One uniform's expected guess: its role and, for a per-light role, its light slot.
struct Expected {
  std::string name;
  Role role;
  int light = 0;
};

// Every expected uniform guessed with its role and slot, a reason given, not taken for a fixed
// value; and nothing else guessed a role.
void expect_roles(const Guesses& g, const std::vector<Expected>& expected) {
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.name);
    const UniformGuess* u = named(g, e.name);
    ASSERT_NE(u, nullptr) << "not among the guesses";
    ASSERT_TRUE(u->role.has_value()) << "no role guessed: " << u->why;
    EXPECT_EQ(spec::role_info(*u->role).name, std::string(spec::role_info(e.role).name));
    EXPECT_EQ(u->light, e.light);
    EXPECT_FALSE(u->why.empty());
    EXPECT_FALSE(u->fixed);
  }
  std::size_t with_role = 0;
  for (const UniformGuess& u : g.uniforms) with_role += u.role.has_value() ? 1 : 0;
  EXPECT_EQ(with_role, expected.size());
}

// The attributes guessed, by key, in the order of the reflection; none left unknown.
void expect_attributes(const Guesses& g, const std::vector<std::pair<std::string, Attribute>>& expected) {
  ASSERT_EQ(g.attributes.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE(expected[i].first);
    EXPECT_EQ(g.attributes[i].name, expected[i].first);
    EXPECT_STREQ(spec::attribute_key(g.attributes[i].attribute), spec::attribute_key(expected[i].second));
    EXPECT_FALSE(g.attributes[i].why.empty());
  }
  EXPECT_TRUE(g.unknown_attributes.empty()) << g.unknown_attributes.front();
}

TEST(InitWords, SplitAtCapitalsAndMarksLowerCasedWithoutTheUniformPrefix) {
  using Words = std::vector<std::string>;
  EXPECT_EQ(words("uLightDirection"), (Words{"light", "direction"}));
  EXPECT_EQ(words("u_worldViewProjection"), (Words{"world", "view", "projection"}));
  EXPECT_EQ(words("MVP"), (Words{"mvp"}));
  EXPECT_EQ(words("MVPMatrix"), (Words{"mvp", "matrix"}));
  EXPECT_EQ(words("lightposn"), (Words{"lightposn"}));
  // A lone u is a word of its own, kept; the prefix goes only before another word.
  EXPECT_EQ(words("u"), (Words{"u"}));
  EXPECT_EQ(words("material.diffuse"), (Words{"material", "diffuse"}));
}

// The shipped tasks' names: the course framework's matrices, coefficients and light.
TEST(InitGuess, TheShippedTasksNames) {
  const Guesses g = guess(reflected({{"uProjectionMatrix", "mat4"},
                                     {"uModelViewMatrix", "mat4"},
                                     {"uNormalMatrix", "mat3"},
                                     {"uKa", "vec3"},
                                     {"uKd", "vec3"},
                                     {"uKs", "vec3"},
                                     {"uKe", "vec3"},
                                     {"uShininess", "float"},
                                     {"uLightAmbient", "vec3"},
                                     {"uLightDiffuse", "vec3"},
                                     {"uLightSpecular", "vec3"},
                                     {"uLightDirection", "vec3"},
                                     {"uLightPosition", "vec3"}},
                                    {"aPosition", "aNormal", "aTexCoord"}, {"fragColor"}));
  expect_roles(g, {{"uProjectionMatrix", Role::projection},
                   {"uModelViewMatrix", Role::model_view},
                   {"uNormalMatrix", Role::normal_matrix},
                   {"uKa", Role::ka},
                   {"uKd", Role::kd},
                   {"uKs", Role::ks},
                   {"uKe", Role::ke},
                   {"uShininess", Role::shininess},
                   {"uLightAmbient", Role::light_ambient},
                   {"uLightDiffuse", Role::light_diffuse},
                   {"uLightSpecular", Role::light_specular},
                   {"uLightDirection", Role::light_direction},
                   {"uLightPosition", Role::light_position}});
  expect_attributes(g, {{"aPosition", Attribute::position},
                        {"aNormal", Attribute::normal},
                        {"aTexCoord", Attribute::texcoord}});
  EXPECT_EQ(g.output, "fragColor");
  EXPECT_EQ(g.light_slots, 1);
  ASSERT_EQ(g.slots.size(), 1u);
  EXPECT_TRUE(g.slots[0].positioned);
  EXPECT_FALSE(g.slots[0].homogeneous);  // a vec3 position
  EXPECT_TRUE(g.slots[0].directed);
  EXPECT_FALSE(g.slots[0].spot);
  EXPECT_FALSE(g.slots[0].attenuated);
  ASSERT_NE(g.find(Role::kd), nullptr);
  EXPECT_EQ(g.find(Role::kd)->name, "uKd");
  EXPECT_EQ(g.find(Role::light_diffuse, 1), nullptr);  // no second light
  EXPECT_TRUE(g.has(Role::light_direction));
  EXPECT_FALSE(g.has(Role::spot_direction));
}

// The spot task: the light's direction beside a cutoff is the spot's axis.
TEST(InitGuess, ALightDirectionBesideACutoffIsTheSpotsAxis) {
  const Guesses g = guess(reflected({{"uLightPosition", "vec3"},
                                     {"uLightDirection", "vec3"},
                                     {"uSpotCosCutoff", "float"},
                                     {"uSpotExponent", "float"}}));
  expect_roles(g, {{"uLightPosition", Role::light_position},
                   {"uLightDirection", Role::spot_direction},
                   {"uSpotCosCutoff", Role::spot_cos_cutoff},
                   {"uSpotExponent", Role::spot_exponent}});
  EXPECT_NE(named(g, "uLightDirection")->why.find("cutoff"), std::string::npos)
      << named(g, "uLightDirection")->why;
  ASSERT_EQ(g.slots.size(), 1u);
  EXPECT_TRUE(g.slots[0].spot);
  EXPECT_TRUE(g.slots[0].positioned);
  EXPECT_FALSE(g.slots[0].directed);  // the spot's axis is no directional light's direction
}

// The framework of the lecture's slides: the object's colour, float strengths, one light colour.
TEST(InitGuess, TheFrameworksColourStrengthsAndLightColour) {
  const Guesses g = guess(reflected({{"uColor", "vec3"},
                                     {"uAmbientStrength", "float"},
                                     {"uSpecularStrength", "float"},
                                     {"uLightColor", "vec3"},
                                     {"uLightPosition", "vec3"}}));
  expect_roles(g, {{"uColor", Role::object_colour},
                   {"uAmbientStrength", Role::ka},
                   {"uSpecularStrength", Role::ks},
                   {"uLightColor", Role::light_colour},
                   {"uLightPosition", Role::light_position}});
}

// learnopengl.com: the matrices apart, a Material and a Light struct, the eye, and the basic
// lighting chapter's plain uniforms.
TEST(InitGuess, LearnOpenGLsNames) {
  const Guesses materials = guess(reflected({{"model", "mat4"},
                                             {"view", "mat4"},
                                             {"projection", "mat4"},
                                             {"material.ambient", "vec3"},
                                             {"material.diffuse", "vec3"},
                                             {"material.specular", "vec3"},
                                             {"material.shininess", "float"},
                                             {"light.position", "vec3"},
                                             {"light.ambient", "vec3"},
                                             {"light.diffuse", "vec3"},
                                             {"light.specular", "vec3"},
                                             {"light.constant", "float"},
                                             {"light.linear", "float"},
                                             {"light.quadratic", "float"},
                                             {"viewPos", "vec3"}},
                                            {"aPos", "aNormal"}, {"FragColor"}));
  expect_roles(materials, {{"model", Role::model},
                           {"view", Role::view},
                           {"projection", Role::projection},
                           {"material.ambient", Role::ka},
                           {"material.diffuse", Role::kd},
                           {"material.specular", Role::ks},
                           {"material.shininess", Role::shininess},
                           {"light.position", Role::light_position},
                           {"light.ambient", Role::light_ambient},
                           {"light.diffuse", Role::light_diffuse},
                           {"light.specular", Role::light_specular},
                           {"light.constant", Role::attenuation_constant},
                           {"light.linear", Role::attenuation_linear},
                           {"light.quadratic", Role::attenuation_quadratic},
                           {"viewPos", Role::camera_position}});
  expect_attributes(materials, {{"aPos", Attribute::position}, {"aNormal", Attribute::normal}});
  EXPECT_EQ(materials.output, "FragColor");
  ASSERT_EQ(materials.slots.size(), 1u);
  EXPECT_TRUE(materials.slots[0].positioned);
  EXPECT_TRUE(materials.slots[0].attenuated);
  EXPECT_FALSE(materials.slots[0].directed);

  const Guesses basic = guess(reflected({{"model", "mat4"},
                                         {"view", "mat4"},
                                         {"projection", "mat4"},
                                         {"lightPos", "vec3"},
                                         {"viewPos", "vec3"},
                                         {"lightColor", "vec3"},
                                         {"objectColor", "vec3"}}));
  expect_roles(basic, {{"model", Role::model},
                       {"view", Role::view},
                       {"projection", Role::projection},
                       {"lightPos", Role::light_position},
                       {"viewPos", Role::camera_position},
                       {"lightColor", Role::light_colour},
                       {"objectColor", Role::object_colour}});
  EXPECT_EQ(basic.light_slots, 1);
}

// The OpenGL 4 Shading Language Cookbook: MVP, a vec4 Light.Position, La and L, the Material
// struct, and the Vertex* attributes.
TEST(InitGuess, TheCookbooksNames) {
  const Guesses g = guess(reflected({{"MVP", "mat4"},
                                     {"ModelViewMatrix", "mat4"},
                                     {"NormalMatrix", "mat3"},
                                     {"ProjectionMatrix", "mat4"},
                                     {"Light.Position", "vec4"},
                                     {"Light.La", "vec3"},
                                     {"Light.L", "vec3"},
                                     {"Material.Ka", "vec3"},
                                     {"Material.Kd", "vec3"},
                                     {"Material.Ks", "vec3"},
                                     {"Material.Shininess", "float"}},
                                    {"VertexPosition", "VertexNormal", "VertexTexCoord"}, {"FragColor"}));
  expect_roles(g, {{"MVP", Role::model_view_projection},
                   {"ModelViewMatrix", Role::model_view},
                   {"NormalMatrix", Role::normal_matrix},
                   {"ProjectionMatrix", Role::projection},
                   {"Light.Position", Role::light_position},
                   {"Light.La", Role::light_ambient},
                   // The light's one intensity beside its own ambient one: diffuse and specular.
                   {"Light.L", Role::light_intensity},
                   {"Material.Ka", Role::ka},
                   {"Material.Kd", Role::kd},
                   {"Material.Ks", Role::ks},
                   {"Material.Shininess", Role::shininess}});
  EXPECT_FALSE(g.has(Role::light_colour));
  EXPECT_NE(named(g, "Light.L")->why.find("ambient"), std::string::npos) << named(g, "Light.L")->why;
  ASSERT_EQ(g.slots.size(), 1u);
  EXPECT_TRUE(g.slots[0].positioned);
  EXPECT_TRUE(g.slots[0].homogeneous);  // a vec4: a point and a directional light both
  EXPECT_FALSE(g.slots[0].directed);
  // VertexPosition is the position (its "tex" is inside "vertex"), VertexTexCoord the texture
  // coordinates (its word "vertex" does not make it a position).
  expect_attributes(g, {{"VertexPosition", Attribute::position},
                        {"VertexNormal", Attribute::normal},
                        {"VertexTexCoord", Attribute::texcoord}});
}

// The attributes in another order: each still by its own name.
TEST(InitGuess, TheCookbooksTextureCoordinatesBeforeItsPosition) {
  const Guesses g = guess(reflected({}, {"VertexTexCoord", "VertexNormal", "VertexPosition"}));
  expect_attributes(g, {{"VertexTexCoord", Attribute::texcoord},
                        {"VertexNormal", Attribute::normal},
                        {"VertexPosition", Attribute::position}});
}

// WebGL tutorials (webglfundamentals): u_world names, a mat4 inverse transpose, and a direction
// toward the light, which is not light_direction.
TEST(InitGuess, WebGLTutorialsNames) {
  const Guesses g = guess(reflected({{"u_worldViewProjection", "mat4"},
                                     {"u_world", "mat4"},
                                     {"u_worldInverseTranspose", "mat4"},
                                     {"u_viewProjection", "mat4"},
                                     {"u_lightWorldPosition", "vec3"},
                                     {"u_viewWorldPosition", "vec3"},
                                     {"u_reverseLightDirection", "vec3"}},
                                    {"a_position", "a_normal", "a_texcoord"}, {"outColor"}));
  expect_roles(g, {{"u_worldViewProjection", Role::model_view_projection},
                   {"u_world", Role::model},
                   {"u_worldInverseTranspose", Role::normal_matrix},
                   {"u_viewProjection", Role::view_projection},
                   {"u_lightWorldPosition", Role::light_position},
                   {"u_viewWorldPosition", Role::camera_position}});
  const UniformGuess* reverse = named(g, "u_reverseLightDirection");
  ASSERT_NE(reverse, nullptr);
  EXPECT_FALSE(reverse->role.has_value());
  EXPECT_FALSE(reverse->fixed);
  EXPECT_NE(reverse->why.find("toward the light"), std::string::npos) << reverse->why;
  EXPECT_FALSE(g.has(Role::light_direction));
  expect_attributes(g, {{"a_position", Attribute::position},
                        {"a_normal", Attribute::normal},
                        {"a_texcoord", Attribute::texcoord}});
  EXPECT_EQ(g.output, "outColor");
  // The one way of spelling a view-projection with marks between the words.
  const Guesses snake = guess(reflected({{"u_view_projection", "mat4"}}));
  expect_roles(snake, {{"u_view_projection", Role::view_projection}});
}

// A homework framework (CSE167): bare coefficient names, light arrays of ten declared for the
// two lights the battery uses, a light count and a switch.
TEST(InitGuess, AHomeworkFrameworksArraysCountAndSwitch) {
  const Guesses g = guess(reflected({{"ambient", "vec4"},
                                     {"diffuse", "vec4"},
                                     {"specular", "vec4"},
                                     {"emission", "vec4"},
                                     {"shininess", "float"},
                                     {"lightposn", "vec4", 10},
                                     {"lightcolor", "vec4", 10},
                                     {"numused", "int"},
                                     {"enablelighting", "bool"}}));
  expect_roles(g, {{"ambient", Role::ka},
                   {"diffuse", Role::kd},
                   {"specular", Role::ks},
                   {"emission", Role::ke},
                   {"shininess", Role::shininess},
                   {"lightposn[0]", Role::light_position, 0},
                   {"lightposn[1]", Role::light_position, 1},
                   {"lightcolor[0]", Role::light_colour, 0},
                   {"lightcolor[1]", Role::light_colour, 1},
                   {"numused", Role::light_count}});
  static_assert(kMaxGuessedSlots == 2);
  // Elements past the battery's lights, and the array as a whole, are not among the guesses.
  for (const char* left_out : {"lightposn", "lightposn[2]", "lightposn[9]", "lightcolor", "lightcolor[2]"})
    EXPECT_EQ(named(g, left_out), nullptr) << left_out;
  EXPECT_EQ(g.uniforms.size(), 11u);
  EXPECT_EQ(named(g, "lightposn[1]")->type, "vec4");
  EXPECT_EQ(g.light_slots, 2);
  ASSERT_EQ(g.slots.size(), 2u);
  for (const SlotKinds& slot : g.slots) {
    EXPECT_TRUE(slot.positioned);
    EXPECT_TRUE(slot.homogeneous);
  }
  const UniformGuess* lighting = named(g, "enablelighting");
  ASSERT_NE(lighting, nullptr);
  EXPECT_FALSE(lighting->role.has_value());
  EXPECT_TRUE(lighting->fixed);
  EXPECT_FALSE(lighting->why.empty());
  EXPECT_FALSE(named(g, "numused")->fixed);
}

// A cloth simulator: snake-case matrices and in_ attributes, a tangent among them.
TEST(InitGuess, AClothSimulatorsNames) {
  const Guesses g = guess(reflected({{"u_view_projection", "mat4"}, {"u_model", "mat4"}},
                                    {"in_position", "in_normal", "in_uv", "in_tangent"}));
  expect_roles(g, {{"u_view_projection", Role::view_projection}, {"u_model", Role::model}});
  expect_attributes(g, {{"in_position", Attribute::position},
                        {"in_normal", Attribute::normal},
                        {"in_uv", Attribute::texcoord},
                        {"in_tangent", Attribute::tangent}});
}

// Two structs of lights: each its own slot, in the order they are first met.
TEST(InitGuess, TwoLightStructsAreTwoSlots) {
  const Guesses g = guess(reflected({{"uLamp.position", "vec3"},
                                     {"uLamp.diffuse", "vec3"},
                                     {"uLamp.constant", "float"},
                                     {"uLamp.linear", "float"},
                                     {"uLamp.quadratic", "float"},
                                     {"uSun.direction", "vec3"},
                                     {"uSun.diffuse", "vec3"}}));
  expect_roles(g, {{"uLamp.position", Role::light_position, 0},
                   {"uLamp.diffuse", Role::light_diffuse, 0},
                   {"uLamp.constant", Role::attenuation_constant, 0},
                   {"uLamp.linear", Role::attenuation_linear, 0},
                   {"uLamp.quadratic", Role::attenuation_quadratic, 0},
                   {"uSun.direction", Role::light_direction, 1},
                   {"uSun.diffuse", Role::light_diffuse, 1}});
  EXPECT_EQ(g.light_slots, 2);
  ASSERT_EQ(g.slots.size(), 2u);
  EXPECT_TRUE(g.slots[0].positioned);
  EXPECT_TRUE(g.slots[0].attenuated);
  EXPECT_FALSE(g.slots[0].directed);
  EXPECT_TRUE(g.slots[1].directed);
  EXPECT_FALSE(g.slots[1].positioned);
  EXPECT_FALSE(g.slots[1].attenuated);
  ASSERT_NE(g.find(Role::light_diffuse, 1), nullptr);
  EXPECT_EQ(g.find(Role::light_diffuse, 1)->name, "uSun.diffuse");
}

// A role guessed twice: the first keeps it, and the second says which one has it.
TEST(InitGuess, ARoleGuessedTwiceStaysWithTheFirst) {
  const Guesses g = guess(reflected({{"uKd", "vec3"}, {"material.diffuse", "vec3"}}));
  expect_roles(g, {{"uKd", Role::kd}});
  const UniformGuess* second = named(g, "material.diffuse");
  ASSERT_NE(second, nullptr);
  EXPECT_FALSE(second->role.has_value());
  EXPECT_FALSE(second->fixed);
  EXPECT_NE(second->why.find("'uKd'"), std::string::npos) << second->why;
  EXPECT_NE(second->why.find("kd"), std::string::npos) << second->why;
  EXPECT_EQ(g.find(Role::kd), named(g, "uKd"));
}

TEST(InitGuess, AnUnknownUniformHasNoRoleAndIsNotFixed) {
  const Guesses g = guess(reflected({{"uWobble", "vec3"}}));
  ASSERT_EQ(g.uniforms.size(), 1u);
  EXPECT_EQ(g.uniforms[0].name, "uWobble");
  EXPECT_EQ(g.uniforms[0].type, "vec3");
  EXPECT_FALSE(g.uniforms[0].role.has_value());
  EXPECT_FALSE(g.uniforms[0].fixed);
  EXPECT_EQ(g.light_slots, 0);
  EXPECT_TRUE(g.slots.empty());
  EXPECT_TRUE(g.output.empty());
}

}  // namespace
}  // namespace grader::init
