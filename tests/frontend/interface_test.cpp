// Tests for frontend/interface: whether the grader can drive a compiled program, and the
// warnings about uniforms it ignores or does not know.
#include "frontend/interface.h"

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "frontend/frontend.h"
#include "report/names.h"
#include "spec/task.h"
#include "support/course_framework.h"

namespace grader::frontend {
namespace {

const std::string kGoodVertex =
    "#version 330 core\n"
    "in vec3 aPosition;\n"
    "in vec3 aNormal;\n"
    "uniform mat4 uProjectionMatrix;\n"
    "uniform mat4 uModelViewMatrix;\n"
    "out vec3 vNormal;\n"
    "void main() {\n"
    "  vNormal = aNormal;\n"
    "  gl_Position = uProjectionMatrix * uModelViewMatrix * vec4(aPosition, 1.0);\n"
    "}\n";

// uKa * uLightAmbient + uKd * uLightDiffuse * vNormal.z, with `shininess` spliced in.
std::string fragment_source(const std::string& declarations, const std::string& extra) {
  return "#version 330 core\n"
         "in vec3 vNormal;\n"
         "uniform vec3 uKa;\n"
         "uniform vec3 uKd;\n"
         "uniform vec3 uLightAmbient;\n"
         "uniform vec3 uLightDiffuse;\n" +
         declarations +
         "out vec4 fragColor;\n"
         "void main() {\n"
         "  vec3 c = uKa * uLightAmbient + uKd * uLightDiffuse * max(vNormal.z, 0.0);\n"
         "  fragColor = vec4(c" +
         extra +
         ", 1.0);\n"
         "}\n";
}

spec::Task task_requiring(std::vector<std::string> required) {
  spec::Task task = testing::course_framework_task();
  task.name = "interface";
  task.interface.required_uniforms = std::move(required);
  task.terms = {{spec::Term::ambient, 1.0, {}}, {spec::Term::diffuse, 1.0, {}}};
  return task;
}

const spec::Task kTask =
    task_requiring({"uProjectionMatrix", "uModelViewMatrix", "uKa", "uKd", "uLightAmbient", "uLightDiffuse"});

InterfaceCheck check(const std::string& vertex, const std::string& fragment, const spec::Task& task = kTask) {
  const Analysis analysis = analyze({"t_vert.glsl", vertex}, {"t_frag.glsl", fragment});
  EXPECT_TRUE(analysis.linked) << "the test shaders must compile and link";
  return check_interface(analysis, task);
}

const Finding* find_code(const InterfaceCheck& c, const std::string& code) {
  auto it = std::find_if(c.findings.begin(), c.findings.end(),
                         [&](const Finding& f) { return report::code_name(f.code) == code; });
  return it == c.findings.end() ? nullptr : &*it;
}

std::string codes(const InterfaceCheck& c) {
  std::string out;
  for (const Finding& f : c.findings) out += report::code_name(f.code) + " ";
  return out;
}

TEST(InterfaceCheck, GoodProgramIsDrivable) {
  const InterfaceCheck c = check(kGoodVertex, fragment_source("", ""));
  EXPECT_TRUE(c.drivable) << codes(c);
  EXPECT_EQ(c.color_output, "fragColor");
  EXPECT_TRUE(c.findings.empty()) << codes(c);
}

// More values between the stages than GLSL 3.30 promises (15 vec4): not drivable, the same on
// every driver (one refuses such a program with a page of errors, another crashes on it).
std::string vertex_with_varyings(int count, const std::string& type) {
  std::string declarations, writes;
  for (int i = 0; i < count; ++i) {
    declarations += "out " + type + " vX" + std::to_string(i) + ";\n";
    writes += "  vX" + std::to_string(i) + " = " + type + "(" + std::to_string(i) + ".0);\n";
  }
  return "#version 330 core\nin vec3 aPosition;\nin vec3 aNormal;\nuniform mat4 uProjectionMatrix;\n"
         "uniform mat4 uModelViewMatrix;\nout vec3 vNormal;\n" +
         declarations + "void main() {\n" + writes +
         "  vNormal = aNormal;\n  gl_Position = uProjectionMatrix * uModelViewMatrix * vec4(aPosition, "
         "1.0);\n}\n";
}

// The fragment shader that reads them all.
std::string fragment_reading(int count, const std::string& type) {
  std::string declarations, sum = "0.0";
  for (int i = 0; i < count; ++i) {
    declarations += "in " + type + " vX" + std::to_string(i) + ";\n";
    sum += " + vX" + std::to_string(i) + "[0][0]";
  }
  if (!type.starts_with("mat")) {  // a matrix's first number is [0][0]; a vector's .x; a float itself
    const std::string element = type == "float" ? "" : ".x";
    for (std::size_t at; (at = sum.find("[0][0]")) != std::string::npos;) sum.replace(at, 6, element);
  }
  return fragment_source(declarations, " * (1.0 + 1e-30 * (" + sum + "))");
}

TEST(InterfaceCheck, MoreVaryingsThanGlsl330PromisesAreNotDrivable) {
  const InterfaceCheck many = check(vertex_with_varyings(200, "vec4"), fragment_reading(200, "vec4"));
  EXPECT_FALSE(many.drivable);
  const Finding* f = find_code(many, "interface.too_many_varyings");
  ASSERT_NE(f, nullptr) << codes(many);
  EXPECT_NE(f->message.find("803 numbers"), std::string::npos) << f->message;  // vNormal's 3 too
  EXPECT_NE(f->message.find("GL_MAX_VARYING_COMPONENTS"), std::string::npos) << f->message;
  // A mat4 holds 16 numbers: 4 of them and vNormal are 67.
  EXPECT_NE(find_code(check(vertex_with_varyings(4, "mat4"), fragment_reading(4, "mat4")),
                      "interface.too_many_varyings"),
            nullptr);
  // 14 vec4 and vNormal (59) fit, so do 50 floats (53); and what the fragment shader does not
  // read does not count.
  const InterfaceCheck fits = check(vertex_with_varyings(14, "vec4"), fragment_reading(14, "vec4"));
  EXPECT_EQ(find_code(fits, "interface.too_many_varyings"), nullptr) << codes(fits);
  const InterfaceCheck floats = check(vertex_with_varyings(50, "float"), fragment_reading(50, "float"));
  EXPECT_EQ(find_code(floats, "interface.too_many_varyings"), nullptr) << codes(floats);
  const InterfaceCheck unread = check(vertex_with_varyings(40, "vec4"), fragment_source("", ""));
  EXPECT_EQ(find_code(unread, "interface.too_many_varyings"), nullptr) << codes(unread);
  // An array counts each element: 16 vec4 and vNormal are 67.
  std::string vertex = vertex_with_varyings(0, "vec4");
  vertex.replace(vertex.find("void main() {\n"), 14, "out vec4 vArr[16];\nvoid main() {\n  vArr[3] = vec4(1.0);\n");
  const InterfaceCheck array = check(vertex, fragment_source("in vec4 vArr[16];\n", " * vArr[3].x"));
  const Finding* a = find_code(array, "interface.too_many_varyings");
  ASSERT_NE(a, nullptr) << codes(array);
  EXPECT_NE(a->message.find("67 numbers"), std::string::npos) << a->message;
}

TEST(InterfaceCheck, MissingPositionIsNotDrivable) {
  const std::string vertex =
      "#version 330 core\n"
      "in vec3 aNormal;\n"
      "out vec3 vNormal;\n"
      "void main() {\n"
      "  vNormal = aNormal;\n"
      "  gl_Position = vec4(aNormal, 1.0);\n"
      "}\n";
  const InterfaceCheck c = check(vertex, fragment_source("", ""));
  EXPECT_FALSE(c.drivable);
  const Finding* f = find_code(c, "interface.no_position");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_EQ(f->severity, Severity::error);
  EXPECT_NE(f->message.find("aPosition"), std::string::npos);
  EXPECT_FALSE(f->hint.empty());
}

TEST(InterfaceCheck, DeclaredButUnusedPositionIsNotDrivable) {
  const std::string vertex =
      "#version 330 core\n"
      "in vec3 aPosition;\n"
      "in vec3 aNormal;\n"
      "out vec3 vNormal;\n"
      "void main() {\n"
      "  vNormal = aNormal;\n"
      "  gl_Position = vec4(aNormal, 1.0);\n"
      "}\n";
  const InterfaceCheck c = check(vertex, fragment_source("", ""));
  EXPECT_FALSE(c.drivable);
  EXPECT_NE(find_code(c, "interface.no_position"), nullptr) << codes(c);
}

TEST(InterfaceCheck, Vec2PositionIsNotDrivable) {
  const std::string vertex =
      "#version 330 core\n"
      "in vec2 aPosition;\n"
      "in vec3 aNormal;\n"
      "out vec3 vNormal;\n"
      "void main() {\n"
      "  vNormal = aNormal;\n"
      "  gl_Position = vec4(aPosition, 0.0, 1.0);\n"
      "}\n";
  const InterfaceCheck c = check(vertex, fragment_source("", ""));
  EXPECT_FALSE(c.drivable);
  const Finding* f = find_code(c, "interface.attribute_type");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_NE(f->message.find("vec2"), std::string::npos) << f->message;
  EXPECT_NE(f->hint.find("in vec3 aPosition;"), std::string::npos) << f->hint;
}

TEST(InterfaceCheck, UnknownAttributeIsNotDrivable) {
  const std::string vertex =
      "#version 330 core\n"
      "in vec3 aPosition;\n"
      "in vec2 aTexCoord;\n"
      "out vec3 vNormal;\n"
      "void main() {\n"
      "  vNormal = vec3(aTexCoord, 1.0);\n"
      "  gl_Position = vec4(aPosition, 1.0);\n"
      "}\n";
  // A task that declares no texture coordinates: aTexCoord is one it does not declare.
  spec::Task task = kTask;
  task.interface.texcoord = {};
  const InterfaceCheck c = check(vertex, fragment_source("", ""), task);
  EXPECT_FALSE(c.drivable);
  const Finding* f = find_code(c, "interface.unknown_attribute");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_NE(f->message.find("'aTexCoord', which this task does not declare"), std::string::npos) << f->message;
  EXPECT_NE(f->hint.find("The grader feeds aPosition and aNormal"), std::string::npos) << f->hint;
  // One that declares them, as the shipped tasks do: fed, as a vec2 (or wider), not as a float.
  task.interface.texcoord.name = "aTexCoord";
  EXPECT_EQ(find_code(check(vertex, fragment_source("", ""), task), "interface.unknown_attribute"), nullptr);
  std::string scalar = vertex;
  scalar.replace(scalar.find("in vec2 aTexCoord"), 17, "in float aTexCoord");
  scalar.replace(scalar.find("vec3(aTexCoord, 1.0)"), 20, "vec3(aTexCoord)");
  const InterfaceCheck scalar_check = check(scalar, fragment_source("", ""), task);
  const Finding* type = find_code(scalar_check, "interface.attribute_type");
  ASSERT_NE(type, nullptr);
  EXPECT_NE(type->message.find("declared as float, but the grader gives a vec2"), std::string::npos) << type->message;
}

TEST(InterfaceCheck, NoColourOutputIsNotDrivable) {
  const std::string fragment =
      "#version 330 core\n"
      "in vec3 vNormal;\n"
      "uniform vec3 uKa;\n"
      "void main() {\n"
      "  vec3 c = uKa * vNormal;\n"
      "}\n";
  const InterfaceCheck c = check(kGoodVertex, fragment, task_requiring({}));
  EXPECT_FALSE(c.drivable);
  EXPECT_NE(find_code(c, "interface.no_color_output"), nullptr) << codes(c);
  EXPECT_TRUE(c.color_output.empty());
}

TEST(InterfaceCheck, FloatColourOutputIsNotDrivable) {
  const std::string fragment =
      "#version 330 core\n"
      "in vec3 vNormal;\n"
      "out float fragColor;\n"
      "void main() { fragColor = vNormal.x; }\n";
  const InterfaceCheck c = check(kGoodVertex, fragment, task_requiring({}));
  EXPECT_FALSE(c.drivable);
  EXPECT_NE(find_code(c, "interface.color_output_type"), nullptr) << codes(c);
}

TEST(InterfaceCheck, IntShininessHasTheWrongType) {
  const InterfaceCheck c =
      check(kGoodVertex, fragment_source("uniform int uShininess;\n", " * float(uShininess)"));
  EXPECT_FALSE(c.drivable);
  const Finding* f = find_code(c, "interface.uniform_type");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_EQ(f->severity, Severity::error);
  EXPECT_NE(f->message.find("uShininess"), std::string::npos) << f->message;
  EXPECT_NE(f->message.find("int"), std::string::npos) << f->message;
  EXPECT_NE(f->message.find("float"), std::string::npos) << f->message;
  EXPECT_NE(f->hint.find("uniform float uShininess;"), std::string::npos) << f->hint;
}

TEST(InterfaceCheck, FloatShininessIsFine) {
  const InterfaceCheck c =
      check(kGoodVertex, fragment_source("uniform float uShininess;\n", " * uShininess"));
  EXPECT_TRUE(c.drivable) << codes(c);
  EXPECT_EQ(find_code(c, "interface.uniform_type"), nullptr) << codes(c);
}

TEST(InterfaceCheck, UnusedRequiredUniformWarnsButStaysDrivable) {
  // A hard-coded diffuse light: uLightDiffuse is declared but never reaches the colour.
  const std::string fragment =
      "#version 330 core\n"
      "in vec3 vNormal;\n"
      "uniform vec3 uKa;\n"
      "uniform vec3 uKd;\n"
      "uniform vec3 uLightAmbient;\n"
      "uniform vec3 uLightDiffuse;\n"
      "out vec4 fragColor;\n"
      "void main() {\n"
      "  vec3 c = uKa * uLightAmbient + uKd * vec3(0.8) * max(vNormal.z, 0.0);\n"
      "  fragColor = vec4(c, 1.0);\n"
      "}\n";
  const InterfaceCheck c = check(kGoodVertex, fragment);
  EXPECT_TRUE(c.drivable) << codes(c);
  ASSERT_EQ(c.findings.size(), 1u) << codes(c);
  const Finding& f = c.findings[0];
  EXPECT_EQ(f.code, FindingCode{Rule::interface_uniform_unused});
  EXPECT_EQ(f.severity, Severity::warning);
  EXPECT_EQ(f.term, spec::Term::diffuse);  // uLightDiffuse carries the judged diffuse term
  EXPECT_NE(f.message.find("uLightDiffuse"), std::string::npos) << f.message;
}

TEST(InterfaceCheck, UnusedRequiredUniformOfAnUnjudgedTermHasNoTerm) {
  // uKs carries specular, which this task does not judge.
  spec::Task task = task_requiring({"uKs"});
  const InterfaceCheck c = check(kGoodVertex, fragment_source("", ""), task);
  EXPECT_TRUE(c.drivable);
  const Finding* f = find_code(c, "interface.uniform_unused");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_FALSE(f->term.has_value());
}

TEST(InterfaceCheck, UnknownUniformWarns) {
  const InterfaceCheck c = check(kGoodVertex, fragment_source("uniform vec3 uColour;\n", " + uColour"));
  EXPECT_TRUE(c.drivable) << codes(c);
  const Finding* f = find_code(c, "interface.unknown_uniform");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_EQ(f->severity, Severity::warning);
  EXPECT_NE(f->message.find("uColour"), std::string::npos) << f->message;
  EXPECT_NE(f->message.find("so it stays zero"), std::string::npos) << f->message;
  EXPECT_EQ(f->hint.find("Did you mean"), std::string::npos) << f->hint;  // nothing declared is near
}

// A colour may be a vec4, as a framework's `uniform vec4 uColor` is (set with w = 1), and a
// coefficient or light intensity a float (a scalar strength); nothing else may change its type.
TEST(InterfaceCheck, AColourMayBeAVec4AndNothingElseMayChangeItsType) {
  std::string fragment = fragment_source("", "");
  fragment.replace(fragment.find("uniform vec3 uKd;"), 17, "uniform vec4 uKd;");
  fragment.replace(fragment.find("uKd * uLightDiffuse"), 19, "uKd.rgb * uLightDiffuse");
  const InterfaceCheck colour = check(kGoodVertex, fragment);
  EXPECT_TRUE(colour.drivable) << codes(colour);
  EXPECT_EQ(find_code(colour, "interface.uniform_type"), nullptr) << codes(colour);
  EXPECT_TRUE(spec::role_accepts(spec::Role::light_diffuse, "vec4"));
  EXPECT_FALSE(spec::role_accepts(spec::Role::light_direction, "vec4"));
  EXPECT_FALSE(spec::role_accepts(spec::Role::shininess, "vec4"));
  EXPECT_TRUE(spec::role_accepts(spec::Role::object_colour, "vec4"));
  EXPECT_FALSE(spec::role_accepts(spec::Role::object_colour, "float"));
  EXPECT_TRUE(spec::role_accepts(spec::Role::kd, "float"));
  EXPECT_FALSE(spec::role_accepts(spec::Role::projection, "float"));
}

// A float for a coefficient is a scalar strength: accepted where every value the task gives it is
// grey, refused (with the type to declare) where the task's colour has channels that differ.
TEST(InterfaceCheck, AFloatStrengthIsAcceptedOnlyWhereTheTaskGivesGreyValues) {
  std::string fragment = fragment_source("", "");
  fragment.replace(fragment.find("uniform vec3 uKd;"), 17, "uniform float uKd;");
  spec::Task task = kTask;
  task.scenes.resize(2);
  task.scenes[0].material.kd = glm::vec3(0.5f);
  task.scenes[1].material.kd = glm::vec3(0.2f, 0.5f, 0.8f);
  const InterfaceCheck coloured = check(kGoodVertex, fragment, task);
  const Finding* f = find_code(coloured, "interface.uniform_type");
  ASSERT_NE(f, nullptr) << codes(coloured);
  EXPECT_NE(f->message.find("'uKd' is declared as float"), std::string::npos) << f->message;
  task.scenes[1].material.kd = glm::vec3(0.7f);
  const InterfaceCheck accepted = check(kGoodVertex, fragment, task);
  EXPECT_EQ(find_code(accepted, "interface.uniform_type"), nullptr) << codes(accepted);
}

// A uniform declared with an initializer keeps that value when the task does not set it (GL
// sets it at link): the report says so, not "stays zero".
TEST(InterfaceCheck, AnUnknownUniformWithAnInitializerKeepsItsValue) {
  const InterfaceCheck c =
      check(kGoodVertex, fragment_source("uniform vec3 uColour = vec3(1.0, 0.5, 0.0);\n", " * uColour"));
  const Finding* f = find_code(c, "interface.unknown_uniform");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_NE(f->message.find("so it keeps the value it is declared with, vec3(1.0, 0.5, 0.0)"), std::string::npos)
      << f->message;
}

// A name one or two edits from one the task declares: "did you mean", for uniforms and
// attributes alike; none where two are as near.
TEST(InterfaceCheck, ANameASlipAwayFromADeclaredOneGetsDidYouMean) {
  const InterfaceCheck c =
      check(kGoodVertex, fragment_source("uniform vec3 uLightAmbiant;\n", " + uLightAmbiant"));
  const Finding* f = find_code(c, "interface.unknown_uniform");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_EQ(f->hint.rfind("Did you mean 'uLightAmbient'? ", 0), 0u) << f->hint;
  std::string vertex = kGoodVertex;
  vertex.replace(vertex.find("in vec3 aNormal;"), 16, "in vec3 aNormal;\nin vec2 aTexCoords;");
  vertex.replace(vertex.find("gl_Position ="), 13, "gl_Position = vec4(aTexCoords, 0.0, 0.0) * 0.0 +");
  const InterfaceCheck a = check(vertex, fragment_source("", ""));
  const Finding* g = find_code(a, "interface.unknown_attribute");
  ASSERT_NE(g, nullptr) << codes(a);
  EXPECT_EQ(g->hint.rfind("Did you mean 'aTexCoord'? ", 0), 0u) << g->hint;
}

TEST(InterfaceCheck, SeveralOutputsWarnAndBindTheFirst) {
  const std::string fragment =
      "#version 330 core\n"
      "in vec3 vNormal;\n"
      "layout(location = 0) out vec4 fragColor;\n"
      "layout(location = 1) out vec4 extra;\n"
      "void main() { fragColor = vec4(vNormal, 1.0); extra = vec4(1.0); }\n";
  const InterfaceCheck c = check(kGoodVertex, fragment, task_requiring({}));
  EXPECT_TRUE(c.drivable) << codes(c);
  EXPECT_NE(find_code(c, "interface.several_outputs"), nullptr) << codes(c);
  EXPECT_EQ(c.color_output, "fragColor");
}

TEST(InterfaceCheck, HandBuiltAnalysis) {
  Analysis a;
  a.linked = true;
  a.attributes = {{"aPosition", "vec3"}};
  a.outputs = {{"outColour", "vec4"}};
  a.uniforms = {{"uKa", "vec3"}, {"uLightAmbient", "mat3"}};
  const InterfaceCheck c = check_interface(a, task_requiring({"uKa", "uLightAmbient"}));
  EXPECT_FALSE(c.drivable);
  EXPECT_EQ(c.color_output, "outColour");
  const Finding* f = find_code(c, "interface.uniform_type");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_NE(f->message.find("uLightAmbient"), std::string::npos);
}

}  // namespace
}  // namespace grader::frontend

namespace grader::frontend {
namespace {

// A course with a material struct, an array of light structs and attributes by location.
spec::Task struct_course() {
  spec::Task task;
  task.name = "structs";
  task.terms = {{spec::Term::diffuse, 1.0, {}}};
  spec::Interface& in = task.interface;
  in.uniforms = {{spec::Role::model_view, 0, "uMV", {}},
                 {spec::Role::kd, 0, "mat.kd", {}},
                 {spec::Role::shininess, 0, "mat.shininess", {}},
                 {spec::Role::light_diffuse, 0, "lights[0].diffuse", {}},
                 {spec::Role::light_diffuse, 1, "lights[1].diffuse", {}}};
  in.light_slots = 2;
  in.position = {"", 0, {}};
  in.normal = {"", 1, {}};
  in.required_uniforms = {"mat.kd", "lights[1].diffuse"};
  return task;
}

const std::string kStructVertex =
    "#version 330 core\n"
    "layout(location = 0) in vec3 p;\n"
    "layout(location = 1) in vec3 n;\n"
    "uniform mat4 uMV;\n"
    "out vec3 vN;\n"
    "void main() { vN = n; gl_Position = uMV * vec4(p, 1.0); }\n";

std::string struct_fragment(const std::string& shininess_type) {
  return "#version 330 core\n"
         "struct Material { vec3 kd; " +
         shininess_type +
         " shininess; };\n"
         "struct Light { vec3 diffuse; };\n"
         "uniform Material mat;\n"
         "uniform Light lights[2];\n"
         "in vec3 vN;\n"
         "out vec4 colour;\n"
         "void main() {\n"
         "  vec3 c = mat.kd * (lights[0].diffuse + lights[1].diffuse) * max(vN.z, 0.0);\n"
         "  colour = vec4(c * float(mat.shininess), 1.0);\n"
         "}\n";
}

TEST(InterfaceCheck, StructMembersArrayElementsAndLocationsAreTheCoursesNames) {
  const InterfaceCheck c = check(kStructVertex, struct_fragment("float"), struct_course());
  EXPECT_TRUE(c.drivable) << codes(c);
  EXPECT_EQ(find_code(c, "interface.unknown_uniform"), nullptr) << codes(c);
  EXPECT_EQ(find_code(c, "interface.uniform_unused"), nullptr) << codes(c);
  EXPECT_EQ(find_code(c, "interface.unknown_attribute"), nullptr) << codes(c);
}

TEST(InterfaceCheck, AStructMemberOfTheWrongTypeIsRefusedInItsOwnWords) {
  const InterfaceCheck c = check(kStructVertex, struct_fragment("int"), struct_course());
  EXPECT_FALSE(c.drivable);
  const Finding* f = find_code(c, "interface.uniform_type");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_NE(f->message.find("'mat.shininess' is declared as int"), std::string::npos) << f->message;
  EXPECT_EQ(f->hint, "Declare 'mat.shininess' as a float in its struct.");
}

TEST(InterfaceCheck, AnAttributeAtAnotherLocationIsNotTheCoursesPosition) {
  std::string vertex = kStructVertex;
  vertex.replace(vertex.find("location = 0"), 12, "location = 4");
  const InterfaceCheck c = check(vertex, struct_fragment("float"), struct_course());
  EXPECT_FALSE(c.drivable);
  const Finding* f = find_code(c, "interface.no_position");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_NE(f->message.find("the attribute at location 0"), std::string::npos) << f->message;
}

TEST(InterfaceCheck, TheColourOutputTheCourseNamesIsTheOneRead) {
  spec::Task task = kTask;
  task.interface.output = "outColour";
  const InterfaceCheck c = check(kGoodVertex, fragment_source("", ""), task);
  EXPECT_FALSE(c.drivable);
  const Finding* f = find_code(c, "interface.no_color_output");
  ASSERT_NE(f, nullptr) << codes(c);
  EXPECT_NE(f->message.find("no output named 'outColour'"), std::string::npos) << f->message;
}

}  // namespace
}  // namespace grader::frontend
