// Other courses' conventions, from their task files alone (tests/data/course-*): a course that
// lights in world space with the matrices apart, a material struct, two lights of fixed kinds
// (one fading with distance), attributes by location and a named output; and a course whose
// light has one colour for every term. Each is verified like a shipped task (samples, library,
// CPU oracle of the declared model), and a student's shader is graded in the course's names.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "command.h"
#include "support/files.h"
#include "support/temp_folder.h"

using grader::support::read_file;

namespace grader::testing {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(GRADER_SOURCE_DIR) + "/tests/data/";

CommandResult verify_course(const std::string& course) {
  return run_grader("verify " + kData + course + " --samples " + kData + course + "/submissions --no-cache");
}

TEST(Courses, AWorldSpaceCourseWithTwoLightsAndAttenuationVerifies) {
  const CommandResult r = verify_course("course-world");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(" passed, 0 failed"), std::string::npos) << r.output;
  // Its correct alternative (lighting in view space) passes, each mistake gets its own terms,
  // and the CPU oracle of the declared model (Blinn-Phong, attenuation, two lights) agrees.
  EXPECT_NE(r.output.find("ok    correct-view-space"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ok    mistake-sun-ignored"), std::string::npos) << r.output;
  // Attenuation a few percent too weak: every pixel near the tolerance, the bias over the whole
  // term one way, so specular is wrong too (docs/judging.md section 5).
  EXPECT_NE(r.output.find("ok    mistake-attenuation-weak"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reference against the CPU oracle"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("one light colour"), std::string::npos) << r.output;
}

TEST(Courses, ACourseWithOneLightColourVerifiesAndSaysWhatItCannotTellApart) {
  const CommandResult r = verify_course("course-colour");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("task course-colour: one light colour for every term"), std::string::npos)
      << r.output;
}

// The student's feedback speaks the course's names: its struct members and its matrices.
TEST(Courses, FeedbackUsesTheCoursesOwnNames) {
  const CommandResult r =
      run_grader("check " + kData + "course-world " + kData +
                 "course-world/submissions/course-world/mistake-phong-for-blinn --no-cache");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("material.specular * uLamp.specular"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("h = normalize(l + v)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("normalize(uEye - p)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("uKs"), std::string::npos) << r.output;
}

// A misspelt declaration, or one of the wrong type, is the task author's error at its line.
TEST(Courses, ADeclaredNameTheReferenceLacksOrOfTheWrongTypeIsAnErrorAtItsLine) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  fs::create_directories(dir);
  fs::copy(kData + "course-world/reference", dir / "reference");
  const std::string text = read_file(kData + "course-world/task.toml");
  const auto line_of = [&](const std::string& t, const std::string& needle) {
    return std::to_string(1 + std::count(t.begin(), t.begin() + static_cast<long>(t.find(needle)), '\n'));
  };
  const auto replaced = [](std::string t, const std::string& from, const std::string& to) {
    for (auto at = t.find(from); at != std::string::npos; at = t.find(from, at + to.size()))
      t.replace(at, from.size(), to);
    return t;
  };
  {
    const std::string misspelt = replaced(text, "\"material.diffuse\"", "\"material.difuse\"");
    std::ofstream(dir / "task.toml") << misspelt;
    const CommandResult r = run_grader("verify " + dir.string() + " --no-cache");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("task.toml:" + line_of(misspelt, "kd = ")), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("uses no uniform 'material.difuse'"), std::string::npos) << r.output;
  }
  {
    // kd and shininess swapped: kd, a vec3, declared as the float.
    std::string swapped = replaced(text, "kd = \"material.diffuse\"", "kd = \"material.SHININESS\"");
    swapped = replaced(swapped, "shininess = \"material.shininess\"", "shininess = \"material.diffuse\"");
    swapped = replaced(swapped, "material.SHININESS", "material.shininess");
    std::ofstream(dir / "task.toml") << swapped;
    const CommandResult r = run_grader("verify " + dir.string() + " --no-cache");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("task.toml:" + line_of(swapped, "kd = ")), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("'material.shininess' is a float in the reference"), std::string::npos)
        << r.output;
    // A float may carry a strength, but this task's kd is a colour.
    EXPECT_NE(r.output.find("gives kd channels that differ"), std::string::npos) << r.output;
  }
}

// Uniforms no role covers that the task fixes ([interface.fixed]): a switch and a light count,
// which stay 0 and black the picture out unless the task sets them.
TEST(Courses, UniformsTheTaskFixesAreSetInEverySetup) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  fs::create_directories(dir / "task");
  fs::create_directories(dir / "student");
  const std::string root = GRADER_SOURCE_DIR;
  std::string text = read_file(root + "/tasks/phong/task.toml");
  for (const std::string from : {"\"../../reference/phong\"", "\"../meshes/"}) {
    const std::string to = from == "\"../meshes/" ? "\"" + root + "/tasks/meshes/" : "\"" + root + "/reference/phong\"";
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  }
  std::ofstream(dir / "task" / "task.toml") << text << "\n[interface.fixed]\nuLightingOn = true\nuLightCount = 1\n";
  fs::copy(root + "/reference/phong/phong_vert.glsl", dir / "student" / "phong_vert.glsl");
  std::ifstream fragment_in(root + "/reference/phong/phong_frag.glsl");
  std::string fragment((std::istreambuf_iterator<char>(fragment_in)), std::istreambuf_iterator<char>());
  fragment.replace(fragment.find("out vec4 fragColor;"), 19,
                   "out vec4 fragColor;\nuniform bool uLightingOn;\nuniform int uLightCount;");
  fragment.replace(fragment.find("vec4(ambient + diffuse + specular, 1.0)"), 39,
                   "vec4((ambient + diffuse + specular) * float(uLightingOn) * float(uLightCount), 1.0)");
  std::ofstream(dir / "student" / "phong_frag.glsl") << fragment;

  const std::string student = (dir / "student").string();
  const CommandResult fixed = run_grader("check " + (dir / "task").string() + " " + student + " --no-cache");
  EXPECT_EQ(fixed.exit_code, 0) << fixed.output;
  EXPECT_EQ(fixed.output.find("interface.unknown_uniform"), std::string::npos) << fixed.output;
  // The shipped phong task fixes nothing: both stay 0, a warning each, and the picture is black.
  const CommandResult unset = run_grader("check phong " + student + " --no-cache");
  EXPECT_EQ(unset.exit_code, 1) << unset.output;
  EXPECT_NE(unset.output.find("The uniform 'uLightingOn' is not one the grader sets, so it stays zero"),
            std::string::npos)
      << unset.output;
  // A uniform of another type than the value the task gives it: the student's interface error.
  fragment.replace(fragment.find("uniform int uLightCount;"), 24, "uniform vec3 uLightCount;");
  fragment.replace(fragment.find("float(uLightCount)"), 18, "uLightCount.x");
  std::ofstream(dir / "student" / "phong_frag.glsl") << fragment;
  const CommandResult typed = run_grader("check " + (dir / "task").string() + " " + student + " --no-cache");
  EXPECT_EQ(typed.exit_code, 1) << typed.output;
  EXPECT_NE(typed.output.find("'uLightCount' is declared as vec3, but the task sets it to an int"), std::string::npos)
      << typed.output;
}

}  // namespace
}  // namespace grader::testing

namespace grader::testing {
namespace {

// The framework's own shaders and the lecture's lighting, as the shipped framework tasks have
// them, copied into a folder to be changed.
class FrameworkCopy : public grader::support::TempFolderTest {
 protected:
  void SetUp() override {
    grader::support::TempFolderTest::SetUp();
    fs::create_directories(dir_ / "task");
    fs::create_directories(dir_ / "none");  // no samples
    fs::copy(std::string(GRADER_SOURCE_DIR) + "/reference/framework-phong", dir_ / "reference");
    text_ = read_file(std::string(GRADER_SOURCE_DIR) + "/tasks/framework-phong/task.toml");
    text_ = replaced(text_, "folder = \"../../reference/framework-phong\"", "folder = \"../reference\"");
  }
  static std::string replaced(std::string t, const std::string& from, const std::string& to) {
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return t;
  }
  // The slides' way: the reference holds both strengths (ambient 0.1, specular 0.5, the same in
  // every scene), and the task lists them among its constants.
  void hold_both_strengths() {
    text_ = replaced(text_, "constants = [\"kd\"]", "constants = [\"kd\", \"ka\", \"ks\"]");
    text_ = replaced(text_, "\"uAmbientStrength\", \"uSpecularStrength\", ", "");
    text_ = replaced(text_, "ka              = \"uAmbientStrength\"", "");
    text_ = replaced(text_, "ks              = \"uSpecularStrength\"", "");
    for (const std::string from : {"ka = 0.3,", "ka = 0.15,", "ks = 0.25,", "ks = 0.6,"})
      while (text_.find(from) != std::string::npos)
        text_ = replaced(text_, from, from.substr(0, 5) + (from[1] == 'a' ? "0.1," : "0.5,"));
    const fs::path frag_file = dir_ / "reference" / "framework_frag.glsl";
    frag_ = read_file(frag_file);
    frag_ = replaced(frag_, "uniform float uAmbientStrength;", "const float uAmbientStrength = 0.1;");
    frag_ = replaced(frag_, "uniform float uSpecularStrength;\n", "");
    frag_ = replaced(frag_, "const float uAmbientStrength = 0.1;", "const float uAmbientStrength = 0.1;\nconst float uSpecularStrength = 0.5;");
    std::ofstream(frag_file) << frag_;
  }
  // A copy of the reference as a student hands it in, with `from` replaced by `to`, checked
  // against the task as it stands: the exit code and every term's status; the findings as
  // "code | message" lines into `findings`.
  std::string graded(const std::string& from, const std::string& to, std::string* findings = nullptr) {
    std::ofstream(dir_ / "task" / "task.toml") << text_;
    const fs::path student = dir_ / ("student-" + std::to_string(++students_));
    fs::create_directories(student);
    fs::copy(dir_ / "reference" / "framework_vert.glsl", student / "framework_vert.glsl");
    std::ofstream(student / "framework_frag.glsl") << (from.empty() ? frag_ : replaced(frag_, from, to));
    const CommandResult r = run_grader("check " + (dir_ / "task").string() + " " + student.string() + " --json " +
                                       (student / "report.json").string() + " --no-cache");
    std::string out = std::to_string(r.exit_code);
    const nlohmann::json report = read_json(student / "report.json");
    for (const auto& [term, t] : report["terms"].items()) out += " " + term + "=" + t["status"].get<std::string>();
    if (findings != nullptr)
      for (const auto& f : report["findings"])
        *findings += f["code"].get<std::string>() + " | " + f["message"].get<std::string>() + "\n";
    return out;
  }
  CommandResult verify() {
    std::ofstream(dir_ / "task" / "task.toml") << text_;
    return run_grader("verify " + (dir_ / "task").string() + " --samples " + (dir_ / "none").string() +
                      " --no-cache");
  }
  std::string text_;
  std::string frag_;  // the reference's fragment shader, once hold_both_strengths() has run
  int students_ = 0;
};

// A reference that disagrees with the oracle: verify names the likely cause. The framework's
// stock vertex shader turns normals by the model-view matrix, which a non-uniform scale tilts.
TEST_F(FrameworkCopy, VerifySaysTheReferenceTurnsNormalsByTheModelViewUnderAnUnevenScale) {
  text_ = replaced(text_, "model = { scale = [-1.0, 1.0, 1.0], rotate = [20.0, 35.0, 0.0] }",
                   "model = { scale = [-1.6, 0.6, 1.0], rotate = [20.0, 35.0, 0.0] }");
  const CommandResult r = verify();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the reference reads no normal matrix, and scene 'sphere' scales unevenly"),
            std::string::npos)
      << r.output;
}

// A scene whose object the oracle and the GPU cover differently (here a plane that reaches
// behind the camera, which the oracle leaves out) fails with what to change, not only a number.
TEST_F(FrameworkCopy, VerifySaysWhatToChangeWhenTheCoverageDiffers) {
  text_ += "\n[[scenes]]\nname = \"behind-camera\"\nmesh = { shape = \"plane\", divisions = 1 }\n"
           "camera = { eye = [0.0, -0.5, 0.3], target = [0.0, 1.0, 0.0] }\n"
           "material = { colour = [0.5, 0.5, 0.5], ka = 0.1, kd = 1.0, ks = 0.5, shininess = 32 }\nlights = [\"key\"]\n";
  const CommandResult r = verify();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the reference and the CPU oracle cover different pixels"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("in scene 'behind-camera' (its plane, drawn at 128 px)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("make it larger (the camera closer, a larger scale) or the scene's resolution higher"),
            std::string::npos)
      << r.output;
}

// The slides' shader verbatim: both strengths held in it (ambient 0.1, specular 0.5), so no
// uniform switches off the ambient, diffuse or specular term. The grader splits their render by
// moving the light and the eye (docs/judging.md section 13): verify holds each part to the CPU
// oracle's term, the reference passes, and a strength changed in a copy is that term wrong alone.
TEST_F(FrameworkCopy, TheSlidesShaderWithBothStrengthsHeldIsVerifiedAndGradedTermByTerm) {
  hold_both_strengths();
  const CommandResult verified = verify();
  EXPECT_EQ(verified.exit_code, 0) << verified.output;
  // Every part of every setup against the oracle's term alone.
  EXPECT_NE(verified.output.find("ok    dull-sphere/behind             specular"), std::string::npos) << verified.output;
  EXPECT_NE(verified.output.find("31 passed, 0 failed"), std::string::npos) << verified.output;
  EXPECT_EQ(graded("", ""), "0 ambient=ok diffuse=ok geometry=ok specular=ok");
  EXPECT_EQ(graded("const float uAmbientStrength = 0.1;", "const float uAmbientStrength = 0.3;"),
            "1 ambient=wrong diffuse=ok geometry=ok specular=ok");
  EXPECT_EQ(graded("const float uSpecularStrength = 0.5;", "const float uSpecularStrength = 0.2;"),
            "1 ambient=ok diffuse=ok geometry=ok specular=wrong");
  EXPECT_EQ(graded("float diff = max(dot(norm, lightDir), 0.0);", "float diff = 0.8 * max(dot(norm, lightDir), 0.0);"),
            "1 ambient=ok diffuse=wrong geometry=ok specular=ok");
}

// "Phong with ka and ks of your choice": the strengths free, each student's own fitted, only the
// form judged; a strength that is no single factor (the light's colour left out) is still wrong.
TEST_F(FrameworkCopy, StrengthsEachStudentPicksAreFittedAndOnlyTheFormIsJudged) {
  hold_both_strengths();
  text_ = replaced(text_, "constants = [\"kd\", \"ka\", \"ks\"]", "constants = [\"kd\", \"ka\", \"ks\"]\nfree = [\"ka\", \"ks\"]");
  const CommandResult verified = verify();
  EXPECT_EQ(verified.exit_code, 0) << verified.output;
  std::string findings;
  EXPECT_EQ(graded("const float uAmbientStrength = 0.1;\nconst float uSpecularStrength = 0.5;",
                   "const float uAmbientStrength = 0.25;\nconst float uSpecularStrength = 0.3;", &findings),
            "0 ambient=ok diffuse=ok geometry=ok specular=ok");
  EXPECT_NE(findings.find("ambient.chosen | Your ambient term uses a strength of your own, about 0.25 (the "
                          "assignment's example is 0.1): the assignment lets you choose it"),
            std::string::npos)
      << findings;
  EXPECT_NE(findings.find("specular.chosen | Your specular term uses a strength of your own, about 0.3 "),
            std::string::npos)
      << findings;
  // A strength of one's own is no licence for another form: ambient without the light's colour
  // is wrong under the bluish light, and the diffuse term has no free strength.
  EXPECT_EQ(graded("vec3 ambient = uAmbientStrength * uLightColor;", "vec3 ambient = vec3(uAmbientStrength);"),
            "1 ambient=wrong diffuse=ok geometry=ok specular=ok");
  EXPECT_EQ(graded("float diff = max(dot(norm, lightDir), 0.0);", "float diff = 0.8 * max(dot(norm, lightDir), 0.0);"),
            "1 ambient=ok diffuse=wrong geometry=ok specular=ok");
}

// "Phong with ka, ks and p of your choice": the exponent free too, fitted against the CPU oracle's
// highlight; a highlight of another form (Blinn's half vector) is still wrong.
TEST_F(FrameworkCopy, AnExponentEachStudentPicksIsFittedWithTheStrengths) {
  hold_both_strengths();
  text_ = replaced(text_, "constants = [\"kd\", \"ka\", \"ks\"]",
                   "constants = [\"kd\", \"ka\", \"ks\", \"shininess\"]\nfree = [\"ka\", \"ks\", \"shininess\"]");
  text_ = replaced(text_, "\"uShininess\"]", "]");
  text_ = replaced(text_, "shininess       = \"uShininess\"", "");
  for (const std::string from : {"shininess = 8 }", "shininess = 16 }", "shininess = 4 }", "shininess = 256 }"})
    text_ = replaced(text_, from, "shininess = 32 }");
  frag_ = replaced(frag_, "uniform float uShininess;", "const float uShininess = 32.0;");
  std::ofstream(dir_ / "reference" / "framework_frag.glsl") << frag_;
  const CommandResult verified = verify();
  EXPECT_EQ(verified.exit_code, 0) << verified.output;
  std::string findings;
  EXPECT_EQ(graded("const float uShininess = 32.0;", "const float uShininess = 12.0;", &findings),
            "0 ambient=ok diffuse=ok geometry=ok specular=ok");
  EXPECT_NE(findings.find("specular.chosen | Your specular term uses an exponent of your own, about 12 (the "
                          "assignment's example is 32)"),
            std::string::npos)
      << findings;
  EXPECT_EQ(graded("vec3 reflectDir = reflect(-lightDir, norm);\n    // Clamp before pow: pow of a negative base is undefined (NaN in practice).\n    float spec = pow(max(dot(viewDir, reflectDir), 0.0), uShininess);",
                   "float spec = pow(max(dot(norm, normalize(lightDir + viewDir)), 0.0), uShininess);"),
            "1 ambient=ok diffuse=ok geometry=ok specular=wrong");
}

TEST_F(FrameworkCopy, VerifySaysTheReferenceReadsAUniformTheTaskNeverSets) {
  std::string frag = read_file(dir_ / "reference" / "framework_frag.glsl");
  frag = replaced(frag, "uniform vec3 uColor;", "uniform vec3 uColor;\nuniform float uGain;");
  frag = replaced(frag, "    fb_color = (ambient + diffuse + specular) * uColor;",
                  "    fb_color = (ambient + diffuse + specular) * uColor * uGain;");
  std::ofstream(dir_ / "reference" / "framework_frag.glsl") << frag;
  const CommandResult r = verify();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the reference reads 'uGain', which the task neither declares nor fixes, so it stays zero"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace grader::testing

namespace grader::testing {
namespace {

// A student's copy of a shipped framework task's reference, changed, and the findings its
// report gives.
class FrameworkStudent : public grader::support::TempFolderTest {
 protected:
  void SetUp() override {
    grader::support::TempFolderTest::SetUp();
    fs::create_directories(dir_ / "student");
  }
  // The report's findings as "code | message | hint" lines, for the reference of `task` with
  // `from` replaced by `to` in its fragment shader.
  std::string findings(const std::string& task, const std::string& from, const std::string& to) {
    const fs::path reference = fs::path(GRADER_SOURCE_DIR) / "reference" / task;
    fs::copy(reference / "framework_vert.glsl", dir_ / "student" / "framework_vert.glsl",
             fs::copy_options::overwrite_existing);
    std::string frag = read_file(reference / "framework_frag.glsl");
    const auto at = frag.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at == std::string::npos) return "";
    for (auto a = frag.find(from); a != std::string::npos; a = frag.find(from, a + to.size())) frag.replace(a, from.size(), to);
    std::ofstream(dir_ / "student" / "framework_frag.glsl") << frag;
    const CommandResult r = run_grader("check " + task + " " + (dir_ / "student").string() + " --json " +
                                       (dir_ / "report.json").string() + " --no-cache");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    std::string out;
    const nlohmann::json report = read_json(dir_ / "report.json");
    for (const auto& f : report["findings"])
      out += f["code"].get<std::string>() + " | " + f["message"].get<std::string>() + " | " +
             f.value("hint", std::string()) + "\n";
    return out;
  }
};

// A term that renders black because it reads a misspelt uniform names that uniform, and what
// was meant; the library's look-alike mistakes do not replace that.
TEST_F(FrameworkStudent, ADarkTermNamesTheUndeclaredUniformThatFeedsIt) {
  const std::string f = findings("framework-phong", "uAmbientStrength", "uAmbiantStrength");
  EXPECT_NE(f.find("ambient.missing | "), std::string::npos) << f;
  EXPECT_NE(f.find("Your shader reads 'uAmbiantStrength', which this task does not declare, so it stays zero: did "
                   "you mean 'uAmbientStrength'?"),
            std::string::npos)
      << f;
}

// A strength changed by a factor, in every scene alike, says the factor and what sets the
// strength: the uniform to use as it is, or the value the assignment fixes in the shader.
TEST_F(FrameworkStudent, AStrengthChangedByAFactorSaysTheFactorAndWhatSetsIt) {
  const std::string uniform = findings("framework-phong", "    vec3 ambient = uAmbientStrength * uLightColor;",
                                       "    vec3 ambient = 2.0 * uAmbientStrength * uLightColor;");
  EXPECT_NE(uniform.find("Your ambient term has the right shape but is 2.00 times as bright as expected"),
            std::string::npos)
      << uniform;
  EXPECT_NE(uniform.find("Use uAmbientStrength as the grader sets it, with no factor of your own"), std::string::npos)
      << uniform;
  const std::string constant = findings("framework-headlight", "    vec3 diffuse = diff * lightColor;",
                                        "    vec3 diffuse = 0.8 * diff * lightColor;");
  EXPECT_NE(constant.find("0.80 times as bright as expected"), std::string::npos) << constant;
  EXPECT_NE(constant.find("The assignment fixes the diffuse strength at 1; yours looks like 0.8."), std::string::npos)
      << constant;
}

}  // namespace
}  // namespace grader::testing
