// Tests for frontend/glsl_syntax: the text read into declarations, statements and typed
// expressions at their places, walked in glslang's order.
#include "frontend/glsl_syntax.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace grader::frontend::glsl {
namespace {

std::vector<std::string> texts(const std::vector<Token>& tokens) {
  std::vector<std::string> out;
  for (const Token& t : tokens) out.push_back(t.text);
  return out;
}

TEST(GlslSyntax, TokensLeaveOutCommentsAndPreprocessorLinesAndKeepLongMarks) {
  const std::string text =
      "#version 330 core\n  # define X 1\nx <<= 1.5e-3f; // comment\n/* a\n b */ y++ >= .5 && 0x1Fu;";
  EXPECT_EQ(texts(tokenize(text)), (std::vector<std::string>{"x", "<<=", "1.5e-3f", ";", "y", "++", ">=", ".5",
                                                             "&&", "0x1Fu", ";"}));
  const std::vector<Token> tokens = tokenize(text);
  EXPECT_EQ(text.substr(tokens[0].offset, 1), "x");
  EXPECT_TRUE(tokens[0].identifier());
  EXPECT_EQ(tokens[2].kind, Token::Kind::number);
}

// Every expression of the text, in walk order, as "text: type".
std::vector<std::string> typed(const std::string& text, bool fragment = true) {
  std::optional<Syntax> syntax = Syntax::read(text, fragment);
  EXPECT_TRUE(syntax.has_value()) << text;
  std::vector<std::string> out;
  if (!syntax) return out;
  walk(*syntax, [&](const Expression* e) {
    std::string type = e->type.float_name();
    if (type.empty()) type = e->type.known() ? "other" : "?";
    out.push_back(text.substr(e->begin, e->end - e->begin) + ": " + type + (e->constant ? " const" : ""));
    return true;
  });
  return out;
}

TEST(GlslSyntax, ExpressionsHaveTheirTypes) {
  const std::string text =
      "uniform mat4 M; uniform mat3 N; in vec3 p; in vec4 q;\n"
      "void main() { vec4 a = M * vec4(p, 1.0); vec3 b = N * p; float d = dot(p, q.xyz);\n"
      "  vec3 c = max(p, 0.0); mat3 t = transpose(N); vec2 e = q.zw * 2.0; float f = M[1][2]; }";
  EXPECT_EQ(typed(text), (std::vector<std::string>{
                             "M * vec4(p, 1.0): vec4", "M: mat4", "vec4(p, 1.0): vec4", "p: vec3", "1.0: float const",
                             "N * p: vec3", "N: mat3", "p: vec3", "dot(p, q.xyz): float", "p: vec3", "q.xyz: vec3",
                             "q: vec4", "max(p, 0.0): vec3", "p: vec3", "0.0: float const", "transpose(N): mat3",
                             "N: mat3", "q.zw * 2.0: vec2", "q.zw: vec2", "q: vec4", "2.0: float const",
                             "M[1][2]: float", "M[1]: vec4", "M: mat4", "1: other const", "2: other const"}));
}

TEST(GlslSyntax, ConstantsAreWhatGlslangFolds) {
  // A const with a constant initializer, constructors and calls of constants; not a const
  // parameter, not a uniform, not a texture lookup.
  const std::string text =
      "const float K = 2.0; uniform float u; uniform sampler2D s;\n"
      "float f(const float x) { return x * K; }\n"
      "void main() { float a = K * normalize(vec3(1.0, 2.0, 3.0)).x; float b = u + -K; vec4 c = texture(s, vec2(0.5)); }";
  const std::vector<std::string> got = typed(text);
  const auto has = [&](const std::string& line) { return std::find(got.begin(), got.end(), line) != got.end(); };
  EXPECT_TRUE(has("x * K: float")) << ::testing::PrintToString(got);
  EXPECT_TRUE(has("x: float"));
  EXPECT_TRUE(has("K: float const"));
  EXPECT_TRUE(has("K * normalize(vec3(1.0, 2.0, 3.0)).x: float const"));
  EXPECT_TRUE(has("u + -K: float"));
  EXPECT_TRUE(has("-K: float const"));
  EXPECT_TRUE(has("texture(s, vec2(0.5)): vec4"));
}

TEST(GlslSyntax, ALoopIsWalkedAsGlslangHoldsIt) {
  // init, condition, body, then the step
  const std::string text = "void main() { for (int i = 0; i < 3; i += 1) { float body = 1.5; } }";
  EXPECT_EQ(typed(text), (std::vector<std::string>{"0: other const", "i < 3: other", "i: other", "3: other const",
                                                   "1.5: float const", "i += 1: other", "i: other",
                                                   "1: other const"}));
}

TEST(GlslSyntax, DeclarationsKnowTheirStorageBlocksAndLocations) {
  const std::string text =
      "layout(location = 2) in vec3 aNormal; in vec2 aTexCoord;\n"
      "uniform Material { vec3 kd; float shininess; };\n"
      "out VertexData { vec3 normal; } vOut;\n"
      "flat out int id; struct Light { vec3 position; }; uniform Light lights[2];\n"
      "void main() { vOut.normal = aNormal * kd + lights[1].position; }";
  std::optional<Syntax> syntax = Syntax::read(text, false);
  ASSERT_TRUE(syntax.has_value());
  std::vector<std::string> declared;
  for (const Variable* v : syntax->global_variables()) {
    if (v->builtin) continue;
    std::string what = v->name;
    if (v->storage == Storage::uniform) what += " uniform";
    if (v->storage == Storage::input) what += " in";
    if (v->storage == Storage::output) what += " out";
    if (v->block_member) what += " member";
    if (v->flat) what += " flat";
    if (v->location >= 0) what += " @" + std::to_string(v->location);
    declared.push_back(what);
  }
  EXPECT_EQ(declared, (std::vector<std::string>{"aNormal in @2", "aTexCoord in", "kd uniform member",
                                                "shininess uniform member", "vOut out", "id out flat",
                                                "lights uniform"}));
  EXPECT_EQ(typed(text, false)[0], "vOut.normal = aNormal * kd + lights[1].position: vec3");
  EXPECT_EQ(typed(text, false)[1], "vOut.normal: vec3");
}

TEST(GlslSyntax, UserFunctionsAreCallsOfTheirOwnAndShadowNothingElse) {
  const std::string text =
      "float lambert(vec3 n, vec3 l);\n"
      "void main() { float d = lambert(vec3(0.0), vec3(1.0)); float m = max(d, 0.0); }\n"
      "float lambert(vec3 n, vec3 l) { return dot(n, l); }";
  std::vector<std::string> calls;
  walk(Syntax::read(text, true).value(), [&](const Expression* e) {
    if (e->kind == Expression::Kind::call)
      calls.push_back(e->op + (e->callee == Expression::Callee::function  ? " function"
                               : e->callee == Expression::Callee::builtin ? " builtin"
                                                                          : " constructor"));
    return true;
  });
  EXPECT_EQ(calls, (std::vector<std::string>{"lambert function", "vec3 constructor", "vec3 constructor",
                                             "max builtin", "dot builtin"}));
}

TEST(GlslSyntax, WhatItDoesNotReadIsNoSyntax) {
  EXPECT_FALSE(Syntax::read("void main() { x = ; }", true).has_value());
  EXPECT_FALSE(Syntax::read("void main() {", true).has_value());
  EXPECT_FALSE(Syntax::read("#define F(x) x\nvoid main() { F(1) }", true).has_value());
  EXPECT_TRUE(Syntax::read("", true).has_value());
  // A qualifier and a name with no ';' after them, to the end of the text: unreadable, and at
  // once (it once looped past the end).
  EXPECT_FALSE(Syntax::read("uniform Light", true).has_value());
  EXPECT_FALSE(Syntax::read("layout(location = 0) out", true).has_value());
  // Nesting made to exhaust the stack: unreadable, not a crash.
  EXPECT_FALSE(Syntax::read("void main() { float x = " + std::string(100000, '(') + "1.0" +
                                std::string(100000, ')') + "; }",
                            true)
                   .has_value());
  EXPECT_FALSE(Syntax::read("void main() " + std::string(100000, '{') + std::string(100000, '}'), true).has_value());
  EXPECT_FALSE(Syntax::read("void main() { float x = " + std::string(100000, '-') + "1.0; }", true).has_value());
}

}  // namespace
}  // namespace grader::frontend::glsl
