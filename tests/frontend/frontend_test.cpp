// Tests for frontend/frontend: glslang diagnostics placed in the student's files, reflection
// of the program's interface, and driver info logs.
#include "frontend/frontend.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace grader::frontend {
namespace {

const ShaderFile kVertex{"test_vert.glsl",
                         "#version 330 core\n"
                         "in vec3 aPosition;\n"
                         "in vec3 aNormal;\n"
                         "uniform mat4 uProjectionMatrix;\n"
                         "uniform mat4 uModelViewMatrix;\n"
                         "uniform mat3 uNormalMatrix;\n"
                         "out vec3 vNormal;\n"
                         "void main() {\n"
                         "  vNormal = uNormalMatrix * aNormal;\n"
                         "  gl_Position = uProjectionMatrix * uModelViewMatrix * vec4(aPosition, 1.0);\n"
                         "}\n"};

const ShaderFile kFragment{"test_frag.glsl",
                           "#version 330 core\n"
                           "in vec3 vNormal;\n"
                           "uniform vec3 uKa;\n"
                           "uniform vec3 uLightAmbient;\n"
                           "uniform float uShininess;\n"
                           "uniform vec3 uKs;  // declared, never used: not active\n"
                           "out vec4 fragColor;\n"
                           "void main() {\n"
                           "  fragColor = vec4(uKa * uLightAmbient * uShininess + 0.0 * vNormal, 1.0);\n"
                           "}\n"};

const Variable* find(const std::vector<Variable>& list, const std::string& name) {
  auto it = std::find_if(list.begin(), list.end(), [&](const Variable& v) { return v.name == name; });
  return it == list.end() ? nullptr : &*it;
}

std::string dump(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics)
    out += d.stage + " " + d.where.file + ":" + std::to_string(d.where.line) + ":" +
           std::to_string(d.where.column) + ": " + severity_name(d.severity) + ": " + d.message + "\n";
  return out;
}

std::size_t error_count(const std::vector<Diagnostic>& diagnostics) {
  return static_cast<std::size_t>(
      std::count_if(diagnostics.begin(), diagnostics.end(),
                    [](const Diagnostic& d) { return d.severity == Severity::error; }));
}

TEST(FrontendAnalyze, ValidProgramCompilesLinksAndReflects) {
  const Analysis a = analyze(kVertex, kFragment);
  EXPECT_TRUE(a.vertex_compiled);
  EXPECT_TRUE(a.fragment_compiled);
  EXPECT_TRUE(a.linked);
  EXPECT_EQ(error_count(a.diagnostics), 0u) << dump(a.diagnostics);

  const struct {
    const char* name;
    const char* type;
  } uniforms[] = {{"uProjectionMatrix", "mat4"}, {"uModelViewMatrix", "mat4"},
                  {"uNormalMatrix", "mat3"},     {"uKa", "vec3"},
                  {"uLightAmbient", "vec3"},     {"uShininess", "float"}};
  for (const auto& expected : uniforms) {
    const Variable* u = find(a.uniforms, expected.name);
    ASSERT_NE(u, nullptr) << expected.name;
    EXPECT_EQ(u->type, expected.type) << expected.name;
  }
  EXPECT_EQ(find(a.uniforms, "uKs"), nullptr) << "an unused uniform is not active";
  EXPECT_EQ(a.uniforms.size(), std::size(uniforms));

  ASSERT_EQ(a.attributes.size(), 2u);
  ASSERT_NE(find(a.attributes, "aPosition"), nullptr);
  EXPECT_EQ(find(a.attributes, "aPosition")->type, "vec3");
  ASSERT_NE(find(a.attributes, "aNormal"), nullptr);
  EXPECT_EQ(find(a.attributes, "aNormal")->type, "vec3");

  ASSERT_EQ(a.outputs.size(), 1u);
  EXPECT_EQ(a.outputs[0].name, "fragColor");
  EXPECT_EQ(a.outputs[0].type, "vec4");
}

TEST(FrontendAnalyze, ReflectsOtherTypeNames) {
  const ShaderFile fragment{"t_frag.glsl",
                            "#version 330 core\n"
                            "uniform int uCount;\n"
                            "uniform vec2 uOffset;\n"
                            "uniform vec4 uTint;\n"
                            "uniform bool uFlag;\n"
                            "out vec4 fragColor;\n"
                            "void main() {\n"
                            "  float f = float(uCount) + uOffset.x + (uFlag ? 1.0 : 0.0);\n"
                            "  fragColor = uTint * f;\n"
                            "}\n"};
  const Analysis a = analyze(kVertex, fragment);
  ASSERT_TRUE(a.linked) << dump(a.diagnostics);
  ASSERT_NE(find(a.uniforms, "uCount"), nullptr);
  EXPECT_EQ(find(a.uniforms, "uCount")->type, "int");
  ASSERT_NE(find(a.uniforms, "uOffset"), nullptr);
  EXPECT_EQ(find(a.uniforms, "uOffset")->type, "vec2");
  ASSERT_NE(find(a.uniforms, "uTint"), nullptr);
  EXPECT_EQ(find(a.uniforms, "uTint")->type, "vec4");
  ASSERT_NE(find(a.uniforms, "uFlag"), nullptr);
  EXPECT_EQ(find(a.uniforms, "uFlag")->type, "bool");
}

TEST(FrontendAnalyze, MissingSemicolonIsExplained) {
  const ShaderFile fragment{"broken_frag.glsl",
                            "#version 330 core\n"            // 1
                            "out vec4 fragColor;\n"          // 2
                            "void main() {\n"                // 3
                            "  vec3 c = vec3(1.0)\n"         // 4: no ';'
                            "  fragColor = vec4(c, 1.0);\n"  // 5: where glslang notices
                            "}\n"};
  const Analysis a = analyze(kVertex, fragment);
  EXPECT_TRUE(a.vertex_compiled);
  EXPECT_FALSE(a.fragment_compiled);
  EXPECT_FALSE(a.linked);
  ASSERT_FALSE(a.diagnostics.empty());
  const Diagnostic& d = a.diagnostics.front();
  EXPECT_EQ(d.stage, "fragment");
  EXPECT_EQ(d.where.file, "broken_frag.glsl");
  EXPECT_EQ(d.severity, Severity::error);
  EXPECT_EQ(d.source, "glslang");
  EXPECT_EQ(d.where.line, 5);
  // glslang quotes no token for a syntax error ("'' : syntax error, ..."), so the column is
  // not asserted here; the line and the explanation are what a student needs.
  EXPECT_NE(d.message.find("syntax error"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("is a ';' missing at the end of line 4?"), std::string::npos) << d.message;
}

TEST(FrontendAnalyze, UndeclaredIdentifierPlacedAtToken) {
  const ShaderFile fragment{"u_frag.glsl",
                            "#version 330 core\n"
                            "out vec4 fragColor;\n"
                            "void main() {\n"
                            "  fragColor = vec4(colour, 1.0);\n"
                            "}\n"};
  const Analysis a = analyze(kVertex, fragment);
  EXPECT_FALSE(a.fragment_compiled);
  ASSERT_FALSE(a.diagnostics.empty()) << dump(a.diagnostics);
  const Diagnostic& d = a.diagnostics.front();
  EXPECT_EQ(d.where.line, 4);
  EXPECT_EQ(d.where.column, 20);  // "  fragColor = vec4(" is 19 characters
  EXPECT_NE(d.message.find("'colour'"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("undeclared identifier"), std::string::npos) << d.message;
  EXPECT_EQ(d.message.find("missing at the end"), std::string::npos) << d.message;
  for (const Diagnostic& any : a.diagnostics)
    EXPECT_EQ(any.message.find("compilation terminated"), std::string::npos) << dump(a.diagnostics);
}

TEST(FrontendAnalyze, CascadingErrorsGiveSeveralDiagnostics) {
  const ShaderFile fragment{"many_frag.glsl",
                            "#version 330 core\n"
                            "out vec4 fragColor;\n"
                            "void main() {\n"
                            "  vec3 a = first;\n"   // 4
                            "  vec3 b = second;\n"  // 5
                            "  fragColor = vec4(a + b, 1.0);\n"
                            "}\n"};
  const Analysis a = analyze(kVertex, fragment);
  EXPECT_FALSE(a.fragment_compiled);
  EXPECT_GE(error_count(a.diagnostics), 2u) << dump(a.diagnostics);
  bool line4 = false, line5 = false;
  for (const Diagnostic& d : a.diagnostics) {
    line4 = line4 || (d.where.line == 4 && d.message.find("'first'") != std::string::npos);
    line5 = line5 || (d.where.line == 5 && d.message.find("'second'") != std::string::npos);
  }
  EXPECT_TRUE(line4) << dump(a.diagnostics);
  EXPECT_TRUE(line5) << dump(a.diagnostics);
}

TEST(FrontendAnalyze, SyntaxErrorGivesOneDiagnosticWithoutNoise) {
  // glslang's parser stops at a syntax error; its summary lines ("1 compilation errors. No
  // code generated.", "compilation terminated") are not diagnostics.
  const ShaderFile fragment{"syntax_frag.glsl",
                            "#version 330 core\n"
                            "out vec4 fragColor;\n"
                            "void main() {\n"
                            "  vec3 c = vec3(1.0)\n"         // 4: no ';'
                            "  fragColor = vec4(c, 1.0);\n"  // 5
                            "}\n"};
  const Analysis a = analyze(kVertex, fragment);
  EXPECT_FALSE(a.fragment_compiled);
  ASSERT_EQ(a.diagnostics.size(), 1u) << dump(a.diagnostics);
  EXPECT_EQ(a.diagnostics[0].where.line, 5);
  EXPECT_EQ(a.diagnostics[0].message.find("compilation"), std::string::npos) << dump(a.diagnostics);
}

TEST(FrontendAnalyze, SemicolonExplanationSkipsBlankLines) {
  const ShaderFile fragment{"blank_frag.glsl",
                            "#version 330 core\n"            // 1
                            "out vec4 fragColor;\n"          // 2
                            "void main() {\n"                // 3
                            "  vec3 c = vec3(1.0)\n"         // 4: no ';'
                            "\n"                             // 5
                            "  \t\n"                         // 6
                            "  fragColor = vec4(c, 1.0);\n"  // 7
                            "}\n"};
  const Analysis a = analyze(kVertex, fragment);
  ASSERT_FALSE(a.diagnostics.empty());
  EXPECT_EQ(a.diagnostics[0].where.line, 7);
  EXPECT_NE(a.diagnostics[0].message.find("is a ';' missing at the end of line 4?"), std::string::npos)
      << dump(a.diagnostics);
}

TEST(FrontendAnalyze, IncludeIsRefused) {
  const ShaderFile fragment{"inc_frag.glsl",
                            "#version 330 core\n"
                            "#include \"lighting.glsl\"\n"
                            "out vec4 fragColor;\n"
                            "void main() { fragColor = vec4(1.0); }\n"};
  const Analysis a = analyze(kVertex, fragment);
  EXPECT_FALSE(a.fragment_compiled);
  EXPECT_FALSE(a.linked);
  ASSERT_GE(error_count(a.diagnostics), 1u);
  EXPECT_EQ(a.diagnostics.front().where.line, 2) << dump(a.diagnostics);
  EXPECT_NE(a.diagnostics.front().message.find("include"), std::string::npos) << dump(a.diagnostics);
}

TEST(FrontendAnalyze, IncludeIsRefusedEvenWithTheExtension) {
  const ShaderFile fragment{"inc_frag.glsl",
                            "#version 330 core\n"
                            "#extension GL_GOOGLE_include_directive : require\n"
                            "#include \"lighting.glsl\"\n"
                            "out vec4 fragColor;\n"
                            "void main() { fragColor = vec4(1.0); }\n"};
  const Analysis a = analyze(kVertex, fragment);
  EXPECT_FALSE(a.fragment_compiled) << dump(a.diagnostics);
  EXPECT_GE(error_count(a.diagnostics), 1u);
}

TEST(FrontendAnalyze, VertexErrorsNameTheVertexStage) {
  const ShaderFile vertex{"bad_vert.glsl",
                          "#version 330 core\n"
                          "in vec3 aPosition;\n"
                          "void main() {\n"
                          "  gl_Position = vec4(aPosition, 1.0) * nothing;\n"
                          "}\n"};
  const Analysis a = analyze(vertex, kFragment);
  EXPECT_FALSE(a.vertex_compiled);
  EXPECT_FALSE(a.linked);
  ASSERT_FALSE(a.diagnostics.empty());
  EXPECT_EQ(a.diagnostics.front().stage, "vertex");
  EXPECT_EQ(a.diagnostics.front().where.file, "bad_vert.glsl");
  EXPECT_EQ(a.diagnostics.front().where.line, 4);
  EXPECT_EQ(a.diagnostics.front().where.column, 40);
}

TEST(FrontendAnalyze, SyntaxErrorIsPlacedAtTheUnexpectedMark) {
  // glslang names the token only by the parser's name ("unexpected STAR"); a mark that occurs
  // once in the line is where the error is.
  const ShaderFile fragment{"star_frag.glsl",
                            "#version 330 core\n"
                            "out vec4 fragColor;\n"
                            "void main() {\n"
                            "  float x = 1.0 +* 2.0;\n"  // 4: '*' at column 18
                            "  fragColor = vec4(x);\n"
                            "}\n"};
  const Analysis a = analyze(kVertex, fragment);
  ASSERT_EQ(a.diagnostics.size(), 1u) << dump(a.diagnostics);
  EXPECT_EQ(a.diagnostics[0].where.line, 4);
  EXPECT_EQ(a.diagnostics[0].where.column, 18) << dump(a.diagnostics);
}

TEST(FrontendAnalyze, AmbiguousUnexpectedMarkLeavesTheColumnToTheDriver) {
  const ShaderFile fragment{"stars_frag.glsl",
                            "#version 330 core\n"
                            "out vec4 fragColor;\n"
                            "void main() {\n"
                            "  float x = 1.0 * * 2.0;\n"  // 4: two '*', the second is wrong
                            "  fragColor = vec4(x);\n"
                            "}\n"};
  Analysis a = analyze(kVertex, fragment);
  ASSERT_EQ(a.diagnostics.size(), 1u) << dump(a.diagnostics);
  EXPECT_EQ(a.diagnostics[0].where.column, 0) << "a guess between two marks would be a lie";
  const std::vector<Diagnostic> driver =
      parse_driver_log("0:4(19): error: syntax error, unexpected '*'\n", "fragment", "stars_frag.glsl");
  take_driver_columns(a.diagnostics, driver);
  EXPECT_EQ(a.diagnostics[0].where.column, 19);
}

// Mesa's columns count a line's indentation as one character: a column inside it is the line's
// first mark.
TEST(FrontendDriverColumns, AColumnInsideTheIndentationIsTheLinesFirstMark) {
  std::vector<Diagnostic> ours(1);
  ours[0].stage = "fragment", ours[0].where.line = 2, ours[0].source = "glslang";
  const ShaderFile fragment{"f.glsl", "void main() {\n        float x = 1.0\n}\n"};
  take_driver_columns(ours, parse_driver_log("0:2(2): error: a\n", "fragment", fragment.name), nullptr,
                      &fragment);
  EXPECT_EQ(ours[0].where.column, 9);
}

TEST(FrontendDriverColumns, OnlyTheSameStageAndLineLendAColumn) {
  std::vector<Diagnostic> ours(3);
  ours[0].stage = "fragment", ours[0].where.line = 4, ours[0].source = "glslang";
  ours[1].stage = "vertex", ours[1].where.line = 4, ours[1].source = "glslang";
  ours[2].stage = "fragment", ours[2].where.line = 7, ours[2].where.column = 3, ours[2].source = "glslang";
  const std::vector<Diagnostic> driver =
      parse_driver_log("0:4(9): error: a\n0:7(12): error: b\n", "fragment", "f.glsl");
  take_driver_columns(ours, driver);
  EXPECT_EQ(ours[0].where.column, 9);
  EXPECT_EQ(ours[1].where.column, 0) << "the driver spoke of the fragment stage";
  EXPECT_EQ(ours[2].where.column, 3) << "a column glslang gave is kept";
}

ShaderFile with_version(const std::string& line) {
  return {"version_frag.glsl", line +
                                   "out vec4 fragColor;\n"
                                   "void main() { fragColor = vec4(1.0); }\n"};
}

TEST(FrontendAnalyze, OnlyGlsl330CoreIsAccepted) {
  for (const char* fine : {"#version 330 core\n", "#version 330\n", "  #  version 330 core // course\n",
                           "// lighting\n#version 330 core\n"}) {
    const Analysis a = analyze(kVertex, with_version(fine));
    EXPECT_TRUE(a.fragment_compiled) << fine << dump(a.diagnostics);
    EXPECT_EQ(error_count(a.diagnostics), 0u) << fine << dump(a.diagnostics);
  }
  for (const char* other : {"#version 300 es\nprecision mediump float;\n", "#version 430 core\n",
                            "#version 330 compatibility\n", "#version 450\n", "// comment\n#version 130\n"}) {
    const Analysis a = analyze(kVertex, with_version(other));
    EXPECT_FALSE(a.fragment_compiled) << other;
    const auto refusal = std::find_if(a.diagnostics.begin(), a.diagnostics.end(),
                                      [](const Diagnostic& d) { return d.source == "grader"; });
    ASSERT_NE(refusal, a.diagnostics.end()) << other << dump(a.diagnostics);
    EXPECT_EQ(refusal->severity, Severity::error);
    EXPECT_EQ(refusal->where.file, "version_frag.glsl");
    EXPECT_EQ(refusal->where.line, std::string(other).starts_with("//") ? 2 : 1) << other;
    EXPECT_NE(refusal->message.find("#version 330 core"), std::string::npos) << refusal->message;
  }
}

TEST(FrontendAnalyze, MissingVersionIsRefused) {
  const Analysis a = analyze(kVertex, with_version(""));
  EXPECT_FALSE(a.fragment_compiled);
  ASSERT_EQ(error_count(a.diagnostics), 1u) << dump(a.diagnostics);
  EXPECT_EQ(a.diagnostics[0].where.line, 1);
  EXPECT_NE(a.diagnostics[0].message.find("no '#version' line"), std::string::npos) << dump(a.diagnostics);
}

TEST(FrontendAnalyze, LinkerDetailsStayWithTheirMessage) {
  const ShaderFile vertex{"mismatch_vert.glsl",
                          "#version 330 core\n"
                          "in vec3 aPosition;\n"
                          "out vec3 vNormal;\n"
                          "void main() { vNormal = aPosition; gl_Position = vec4(aPosition, 1.0); }\n"};
  const ShaderFile fragment{"mismatch_frag.glsl",
                            "#version 330 core\n"
                            "in vec4 vNormal;\n"
                            "out vec4 fragColor;\n"
                            "void main() { fragColor = vNormal; }\n"};
  const Analysis a = analyze(vertex, fragment);
  EXPECT_FALSE(a.linked);
  ASSERT_EQ(a.diagnostics.size(), 1u) << dump(a.diagnostics);
  EXPECT_EQ(a.diagnostics[0].stage, "link");
  EXPECT_NE(a.diagnostics[0].message.find("vertex stage: \"vec3 vNormal\"; fragment stage: \"vec4 vNormal\""),
            std::string::npos)
      << dump(a.diagnostics);
}

// `#line N` renumbers the lines after it, so the compilers report lines the file does not have
// (or numbers past any int). Diagnostics stay on the file's own lines, and nothing indexes the
// file by a reported number (issue: `#line` crashed the front end).
ShaderFile fragment_with_line_directive(const std::string& directive) {
  return {"line_frag.glsl",
          "#version 330 core\n"  // 1
              + directive +
              "\n"                             // 2
              "out vec4 fragColor;\n"          // 3
              "void main() {\n"                // 4
              "  vec3 c = vec3(1.0)\n"         // 5: the ';' is missing
              "  fragColor = vec4(c, 1.0);\n"  // 6: where the parser notices
              "}\n"};
}

TEST(FrontendLineDirective, ErrorsStayOnTheFilesOwnLines) {
  for (const std::string directive :
       {"#line 100", "#line 2147483640", "#line 4294967295", "#line 3 7", "#line 99999999999999999999999",
        "#line 0", "#line 0x10", "#line 010", "#line 10+5", "#line (100)", "#define L 100\n#line L",
        "#if 0\n#line 500\n#endif"}) {
    const Analysis a = analyze(kVertex, fragment_with_line_directive(directive));
    EXPECT_FALSE(a.fragment_compiled) << directive;
    ASSERT_GE(error_count(a.diagnostics), 1u) << directive << "\n" << dump(a.diagnostics);
    // The error is where the ';' is missed, whatever the directive: line 6, after its own lines.
    const int extra = static_cast<int>(std::count(directive.begin(), directive.end(), '\n'));
    const auto error = std::find_if(a.diagnostics.begin(), a.diagnostics.end(),
                                    [](const Diagnostic& d) { return d.severity == Severity::error; });
    EXPECT_EQ(error->where.line, 6 + extra) << directive << "\n" << dump(a.diagnostics);
  }
  // Where the numbering can be followed back, the error is on line 6, and the hint names line 5.
  const Analysis a = analyze(kVertex, fragment_with_line_directive("#line 100"));
  ASSERT_FALSE(a.diagnostics.empty());
  EXPECT_EQ(a.diagnostics[0].where.line, 6) << dump(a.diagnostics);
  EXPECT_NE(a.diagnostics[0].message.find("missing at the end of line 5"), std::string::npos)
      << dump(a.diagnostics);
}

// What a compiler sees has no `#line` (frontend::without_line_directives): the lines stay, empty.
TEST(FrontendLineDirective, TheDirectivesAreLeftOutOfWhatIsCompiled) {
  EXPECT_EQ(without_line_directives("a\n#line 100\n  # line 5 7\nb\n#linear\n"), "a\n\n\nb\n#linear\n");
  EXPECT_EQ(without_line_directives("#line 1"), "");
  // A driver's log names lines past any int only when something went wrong: no line, then.
  const std::vector<Diagnostic> out =
      parse_driver_log("0:2147483650(1): error: b\n0:7(3): error: c\n", "fragment", "f.glsl");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].where.line, 0);
  EXPECT_EQ(out[0].where.column, 0);
  EXPECT_EQ(out[1].where.line, 7);
  EXPECT_EQ(out[1].where.column, 3);
}

TEST(FrontendDriverLog, Mesa) {
  const std::vector<Diagnostic> out = parse_driver_log(
      "0:6(2): error: `colour' undeclared\n"
      "\n"
      "0:9(14): warning: unused variable `x'\n",
      "fragment", "phong_frag.glsl");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].stage, "fragment");
  EXPECT_EQ(out[0].where.file, "phong_frag.glsl");
  EXPECT_EQ(out[0].where.line, 6);
  EXPECT_EQ(out[0].where.column, 2);
  EXPECT_EQ(out[0].severity, Severity::error);
  EXPECT_EQ(out[0].message, "`colour' undeclared");
  EXPECT_EQ(out[0].source, "driver");
  EXPECT_EQ(out[1].where.line, 9);
  EXPECT_EQ(out[1].where.column, 14);
  EXPECT_EQ(out[1].severity, Severity::warning);
  EXPECT_EQ(out[1].message, "unused variable `x'");
}

TEST(FrontendDriverLog, Nvidia) {
  const std::vector<Diagnostic> out = parse_driver_log(
      "0(6) : error C1008: undefined variable \"colour\"\r\n"
      "0(12) : warning C7050: \"x\" might be used before being initialized\n",
      "vertex", "phong_vert.glsl");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].stage, "vertex");
  EXPECT_EQ(out[0].where.file, "phong_vert.glsl");
  EXPECT_EQ(out[0].where.line, 6);
  EXPECT_EQ(out[0].where.column, 0);
  EXPECT_EQ(out[0].severity, Severity::error);
  EXPECT_EQ(out[0].message, "undefined variable \"colour\"");
  EXPECT_EQ(out[1].where.line, 12);
  EXPECT_EQ(out[1].severity, Severity::warning);
  EXPECT_EQ(out[1].message, "\"x\" might be used before being initialized");
}

// Mesa's linker runs its errors together on one line; one diagnostic each, the rest counted.
TEST(FrontendDriverLog, ErrorsRunTogetherAreSplitAndTheRestCounted) {
  std::string log = "error: ";
  for (int i = 0; i < 48; ++i)
    log += "insufficient contiguous locations available for vX" + std::to_string(i) + ".error: ";
  log.erase(log.size() - 7);
  const std::vector<Diagnostic> out = parse_driver_log(log + "\n", "link", "");
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].message, "insufficient contiguous locations available for vX0.");
  EXPECT_EQ(out[2].message, "insufficient contiguous locations available for vX2.");
  EXPECT_EQ(out[3].message, "and 45 more errors like these");
}

TEST(FrontendDriverLog, UnrecognisedLinesAreKeptWhole) {
  const std::vector<Diagnostic> out = parse_driver_log("  Link failed: too many varyings  \n\n", "link", "");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].where.line, 0);
  EXPECT_EQ(out[0].where.column, 0);
  EXPECT_EQ(out[0].severity, Severity::error);
  EXPECT_EQ(out[0].message, "Link failed: too many varyings");
  EXPECT_TRUE(parse_driver_log("", "fragment", "f.glsl").empty());
}

}  // namespace
}  // namespace grader::frontend

namespace grader::frontend {
namespace {

// kVertex under another #version line.
ShaderFile vertex_with_version(const std::string& line) {
  ShaderFile vertex = kVertex;
  const std::string own = "#version 330 core\n";
  vertex.text.replace(vertex.text.find(own), own.size(), line);
  return vertex;
}

// The grader's own refusal of a file's #version line, or nullptr.
const Diagnostic* version_refusal(const Analysis& a) {
  const auto found = std::find_if(a.diagnostics.begin(), a.diagnostics.end(),
                                  [](const Diagnostic& d) { return d.source == "grader"; });
  return found == a.diagnostics.end() ? nullptr : &*found;
}

// [files] glsl = "410 core": every file names 4.10, with the core profile or none.
TEST(FrontendAnalyze, ATasksGlsl410IsAcceptedAndOthersRefused) {
  const spec::GlslVersion glsl{410, false, {}};
  for (const char* fine : {"#version 410 core\n", "#version 410\n"}) {
    SCOPED_TRACE(fine);
    const Analysis a = analyze(vertex_with_version(fine), with_version(fine), glsl);
    EXPECT_TRUE(a.vertex_compiled) << dump(a.diagnostics);
    EXPECT_TRUE(a.fragment_compiled) << dump(a.diagnostics);
    EXPECT_TRUE(a.linked) << dump(a.diagnostics);
    EXPECT_EQ(error_count(a.diagnostics), 0u) << dump(a.diagnostics);
    EXPECT_NE(std::find_if(a.uniforms.begin(), a.uniforms.end(),
                           [](const Variable& v) { return v.name == "uNormalMatrix"; }),
              a.uniforms.end());
  }
  const Analysis a = analyze(vertex_with_version("#version 410 core\n"),
                             with_version("// lighting\n#version 330 core\n"), glsl);
  EXPECT_TRUE(a.vertex_compiled) << dump(a.diagnostics);
  EXPECT_FALSE(a.fragment_compiled);
  EXPECT_FALSE(a.linked);
  const Diagnostic* refusal = version_refusal(a);
  ASSERT_NE(refusal, nullptr) << dump(a.diagnostics);
  EXPECT_EQ(refusal->severity, Severity::error);
  EXPECT_EQ(refusal->stage, "fragment");
  EXPECT_EQ(refusal->where.file, "version_frag.glsl");
  EXPECT_EQ(refusal->where.line, 2);
  EXPECT_EQ(refusal->where.column, 1);
  EXPECT_EQ(refusal->message,
            "this file asks for '#version 330 core', but the course's shaders are GLSL 4.10 core: write "
            "'#version 410 core' instead");
  // A file without a #version line is told the task's.
  const Analysis none = analyze(vertex_with_version(""), with_version("#version 410 core\n"), glsl);
  EXPECT_FALSE(none.vertex_compiled);
  ASSERT_NE(version_refusal(none), nullptr) << dump(none.diagnostics);
  EXPECT_NE(version_refusal(none)->message.find("start it with '#version 410 core'"), std::string::npos)
      << version_refusal(none)->message;
}

// [files] glsl = "300 es": the files name 3.00 es (a fragment shader with its precision).
TEST(FrontendAnalyze, ATasksGlslEs300IsAcceptedAndCoreRefused) {
  const spec::GlslVersion glsl{300, true, {}};
  const Analysis a = analyze(vertex_with_version("#version 300 es\n"),
                             with_version("#version 300 es\nprecision mediump float;\n"), glsl);
  EXPECT_TRUE(a.vertex_compiled) << dump(a.diagnostics);
  EXPECT_TRUE(a.fragment_compiled) << dump(a.diagnostics);
  EXPECT_TRUE(a.linked) << dump(a.diagnostics);
  EXPECT_EQ(error_count(a.diagnostics), 0u) << dump(a.diagnostics);
  for (const char* other : {"#version 330 core\n", "#version 410 core\n"}) {
    SCOPED_TRACE(other);
    const Analysis core = analyze(vertex_with_version("#version 300 es\n"), with_version(other), glsl);
    EXPECT_FALSE(core.fragment_compiled);
    const Diagnostic* refusal = version_refusal(core);
    ASSERT_NE(refusal, nullptr) << dump(core.diagnostics);
    EXPECT_EQ(refusal->where.line, 1);
    EXPECT_NE(
        refusal->message.find("but the course's shaders are GLSL ES 3.00: write '#version 300 es' instead"),
        std::string::npos)
        << refusal->message;
  }
}

// Without a task's glsl the course's GLSL is 3.30 core: 4.10 is refused.
TEST(FrontendAnalyze, TheDefaultStillRefuses410) {
  const Analysis a = analyze(kVertex, with_version("#version 410 core\n"));
  EXPECT_FALSE(a.fragment_compiled);
  const Diagnostic* refusal = version_refusal(a);
  ASSERT_NE(refusal, nullptr) << dump(a.diagnostics);
  EXPECT_EQ(refusal->message,
            "this file asks for '#version 410 core', but the course's shaders are GLSL 3.30 core: write "
            "'#version 330 core' instead");
  const Analysis explicit_default = analyze(kVertex, with_version("#version 410\n"), spec::GlslVersion{});
  ASSERT_NE(version_refusal(explicit_default), nullptr) << dump(explicit_default.diagnostics);
  EXPECT_NE(version_refusal(explicit_default)->message.find("write '#version 330 core'"), std::string::npos);
}

}  // namespace
}  // namespace grader::frontend
