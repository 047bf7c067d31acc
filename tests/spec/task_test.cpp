// Tests for spec/task: reading task.toml, and errors that name file, line and column.
#include "spec/task.h"

#include <filesystem>
#include <map>
#include <string>

#include <algorithm>

#include <gtest/gtest.h>

#include "grader/problem.h"

namespace grader::spec {
namespace {

// A spec path inside tasks/phong/, so "../../reference/phong" resolves to a real folder. The
// file itself need not exist: parse_task only uses the path for messages and relative paths.
const std::string kSpecPath = std::string(GRADER_SOURCE_DIR) + "/tasks/phong/test.toml";

// Line numbers below count from 1 at "name".
const std::string kHead =
    "name = \"mini\"\n"                     // 1
    "[files]\n"                             // 2
    "vertex = \"mini_vert.glsl\"\n"         // 3
    "fragment = \"mini_frag.glsl\"\n"       // 4
    "[reference]\n"                         // 5
    "folder = \"../../reference/phong\"\n"  // 6
    "[terms.ambient]\n"                     // 7
    "weight = 3\n"                          // 8
    "[terms.diffuse]\n"                     // 9
    "weight = 7\n";                         // 10

const std::string kLight =
    "[lights.key]\n"                    // 11
    "type = \"directional\"\n"          // 12
    "direction = [-1.0, -0.8, -1.0]\n"  // 13
    "ambient = [0.25, 0.25, 0.3]\n"     // 14
    "diffuse = [0.9, 0.85, 0.8]\n";     // 15

const std::string kScene =
    "[[scenes]]\n"                     // 16
    "name = \"sphere\"\n"              // 17
    "mesh = { shape = \"sphere\" }\n"  // 18
    "lights = [\"key\"]\n";            // 19

// What the shaders and the grader agree on, and the lighting model: last, so that the lines
// above keep their numbers.
const std::string kInterface =
    "[interface]\n"
    "[interface.uniforms]\n"
    "projection = \"uProjectionMatrix\"\n"
    "model_view = \"uModelViewMatrix\"\n"
    "ka = \"uKa\"\n"
    "kd = \"uKd\"\n"
    "ks = \"uKs\"\n"
    "ke = \"uKe\"\n"
    "shininess = \"uShininess\"\n"
    "light_ambient = \"uLightAmbient\"\n"
    "light_diffuse = \"uLightDiffuse\"\n"
    "light_specular = \"uLightSpecular\"\n"
    "light_direction = \"uLightDirection\"\n"
    "light_position = \"uLightPosition\"\n"
    "spot_direction = \"uSpotDirection\"\n"
    "spot_cos_cutoff = \"uSpotCosCutoff\"\n"
    "spot_exponent = \"uSpotExponent\"\n"
    "[interface.attributes]\n"
    "position = \"aPosition\"\n"
    "normal = \"aNormal\"\n"
    "[model]\n"
    "lighting = \"phong\"\n";

const std::string kMinimal = kHead + kLight + kScene;

// A task file's text with kInterface after it.
Result<Task> parse(const std::string& text) { return parse_task(text + kInterface, kSpecPath); }

// Parses text that must fail and returns the problem.
Problem parse_error(const std::string& text) {
  Result<Task> task = parse(text);
  EXPECT_FALSE(task.has_value()) << "the spec was accepted";
  if (task.has_value()) return {};
  return task.error();
}

std::string location(int line, int column) {
  return kSpecPath + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

// The framework's other attributes: optional, by name or location; none fed twice.
TEST(SpecTask, TextureCoordinatesAndTangentsAreDeclaredOrNot) {
  Result<Task> plain = parse(kMinimal);
  ASSERT_TRUE(plain.has_value()) << format_problem(plain.error());
  EXPECT_FALSE(plain->interface.texcoord.declared());
  EXPECT_EQ(plain->interface.declared_attributes(), (std::vector<Attribute>{Attribute::position, Attribute::normal}));
  const auto with = [](const std::string& lines) {
    std::string text = kMinimal + kInterface;
    text.replace(text.find("normal = \"aNormal\"\n"), 18, "normal = \"aNormal\"\n" + lines);
    return parse_task(text, kSpecPath);
  };
  Result<Task> both = with("texcoord = \"aTexCoord\"\ntangent = 4\n");
  ASSERT_TRUE(both.has_value()) << format_problem(both.error());
  EXPECT_EQ(both->interface.texcoord.name, "aTexCoord");
  EXPECT_EQ(both->interface.tangent.location, 4);
  EXPECT_EQ(both->interface.declared_attributes().size(), 4u);
  Result<Task> twice = with("texcoord = \"aNormal\"\n");
  ASSERT_FALSE(twice.has_value());
  EXPECT_NE(twice.error().message.find("the normal and the texcoord cannot share a name"), std::string::npos)
      << twice.error().message;
  Result<Task> unknown = with("colour = \"aColour\"\n");
  ASSERT_FALSE(unknown.has_value());
  EXPECT_NE(unknown.error().message.find("tangent"), std::string::npos) << unknown.error().message;
}

// [interface.fixed]: a bool, an int, a float or a vec3, for uniforms no role covers; not one a
// role sets, not a string.
TEST(SpecTask, FixedUniformsAreReadWithTheirTypes) {
  Result<Task> task = parse_task(kMinimal + kInterface +
                                     "[interface.fixed]\nuOn = true\nuCount = 3\nuStrength = 0.5\n"
                                     "uTint = [1.0, 0.5, 0.0]\n",
                                 kSpecPath);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  std::map<std::string, std::string> types;
  for (const FixedUniform& f : task->interface.fixed) types[f.name] = fixed_type(f);
  EXPECT_EQ(types, (std::map<std::string, std::string>{
                       {"uOn", "bool"}, {"uCount", "int"}, {"uStrength", "float"}, {"uTint", "vec3"}}));
  Result<Task> role = parse_task(kMinimal + kInterface + "[interface.fixed]\nuKd = 1.0\n", kSpecPath);
  ASSERT_FALSE(role.has_value());
  EXPECT_NE(role.error().message.find("'uKd' is in [interface.uniforms] already"), std::string::npos)
      << role.error().message;
  Result<Task> text = parse_task(kMinimal + kInterface + "[interface.fixed]\nuMode = \"on\"\n", kSpecPath);
  ASSERT_FALSE(text.has_value());
  EXPECT_NE(text.error().message.find("must be true or false, a number, or a list of three numbers"),
            std::string::npos)
      << text.error().message;
  EXPECT_GT(text.error().where.line, 0);
}

TEST(SpecTask, MinimalSpecParses) {
  Result<Task> task = parse(kMinimal);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(task->name, "mini");
  EXPECT_EQ(task->vertex_file, "mini_vert.glsl");
  EXPECT_EQ(task->fragment_file, "mini_frag.glsl");
  EXPECT_EQ(task->spec_path, kSpecPath);
  EXPECT_TRUE(
      std::filesystem::equivalent(task->reference_dir, std::string(GRADER_SOURCE_DIR) + "/reference/phong"));
  ASSERT_EQ(task->terms.size(), 2u);
  ASSERT_NE(task->judged(Term::ambient), nullptr);
  EXPECT_DOUBLE_EQ(task->judged(Term::ambient)->weight, 3.0);
  ASSERT_NE(task->judged(Term::diffuse), nullptr);
  EXPECT_DOUBLE_EQ(task->judged(Term::diffuse)->weight, 7.0);
  EXPECT_EQ(task->judged(Term::specular), nullptr);
  // Defaults where the file says nothing.
  EXPECT_DOUBLE_EQ(task->max_score, 10.0);
  EXPECT_EQ(task->resolution, 128);
  EXPECT_FLOAT_EQ(task->tolerance.absolute, 3.0f / 255.0f);
  EXPECT_EQ(task->terms[0].tolerance.edge_radius, task->tolerance.edge_radius);

  ASSERT_EQ(task->lights.size(), 1u);
  ASSERT_EQ(task->lights[0].lights.size(), 1u);
  const Light& light = task->lights[0].lights[0];
  EXPECT_EQ(task->lights[0].name, "key");
  EXPECT_EQ(light.kind, LightKind::directional);
  EXPECT_FLOAT_EQ(light.direction.y, -0.8f);
  EXPECT_FLOAT_EQ(light.ambient.z, 0.3f);
  EXPECT_FLOAT_EQ(light.diffuse.x, 0.9f);
  EXPECT_EQ(light.where.line, 11);
  EXPECT_EQ(task->light("key"), &task->lights[0]);
  EXPECT_EQ(task->light("nope"), nullptr);

  ASSERT_EQ(task->scenes.size(), 1u);
  EXPECT_EQ(task->scenes[0].name, "sphere");
  EXPECT_EQ(task->scenes[0].mesh.shape, "sphere");
  ASSERT_EQ(task->scenes[0].lights.size(), 1u);
  EXPECT_EQ(task->scenes[0].lights[0], "key");
}

TEST(SpecTask, FullSpecValuesAndPerTermTolerance) {
  const std::string text =
      "name = \"full\"\n"
      "title = \"A title\"\n"
      "max_score = 20\n"
      "resolution = 64\n"
      "[files]\n"
      "vertex = \"v.glsl\"\n"
      "fragment = \"f.glsl\"\n"
      "[reference]\n"
      "folder = \"../../reference/phong\"\n"
      "[tolerance]\n"
      "absolute = 0.02\n"
      "edge_radius = 2\n"
      "max_fail_fraction = 0.05\n"
      "[terms.geometry]\n"
      "weight = 0\n"
      "[terms.specular]\n"
      "weight = 4\n"
      "absolute = 0.1\n"
      "[lights.lamp]\n"
      "type = \"spot\"\n"
      "direction = [0, 0, -1]\n"
      "position = [0, 0, 3]\n"
      "specular = [1, 1, 1]\n"
      "cutoff = 25\n"
      "exponent = 4\n"
      "[[scenes]]\n"
      "name = \"torus\"\n"
      "mesh = { shape = \"torus\", major = 0.75, minor = 0.35, rings = 32, sides = 16 }\n"
      "model = { scale = [1.2, 0.8, 1.0], rotate = [40.0, 0.0, 20.0], translate = [0.4, -0.2, 0.0] }\n"
      "camera = { eye = [0.5, 1.5, 3.5], fov = 50 }\n"
      "material = { ks = [0.7, 0.7, 0.5], shininess = 20 }\n"
      "lights = [\"lamp\"]\n" +
      std::string(kInterface)
          .replace(0, std::string("[interface]\n").size(),
                   "[interface]\nrequired_uniforms = [\"uKa\", \"uKd\"]\n");
  Result<Task> task = parse_task(text, kSpecPath);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(task->title, "A title");
  EXPECT_DOUBLE_EQ(task->max_score, 20.0);
  EXPECT_EQ(task->resolution, 64);
  ASSERT_EQ(task->interface.required_uniforms.size(), 2u);
  EXPECT_EQ(task->interface.required_uniforms[1], "uKd");
  EXPECT_FLOAT_EQ(task->tolerance.absolute, 0.02f);
  EXPECT_EQ(task->tolerance.edge_radius, 2);
  EXPECT_FLOAT_EQ(task->tolerance.max_fail_fraction, 0.05f);
  ASSERT_EQ(task->terms.size(), 2u);
  const JudgedTerm* geometry = task->judged(Term::geometry);
  const JudgedTerm* specular = task->judged(Term::specular);
  ASSERT_NE(geometry, nullptr);
  ASSERT_NE(specular, nullptr);
  EXPECT_DOUBLE_EQ(geometry->weight, 0.0);
  EXPECT_FLOAT_EQ(geometry->tolerance.absolute, 0.02f);  // inherits [tolerance]
  EXPECT_DOUBLE_EQ(specular->weight, 4.0);
  EXPECT_FLOAT_EQ(specular->tolerance.absolute, 0.1f);  // its own
  EXPECT_EQ(specular->tolerance.edge_radius, 2);        // the rest inherited
  const Light& lamp = task->lights.at(0).lights.at(0);
  EXPECT_EQ(lamp.kind, LightKind::spot);
  EXPECT_FLOAT_EQ(lamp.position.z, 3.0f);
  EXPECT_FLOAT_EQ(lamp.spot_cutoff_degrees, 25.0f);
  EXPECT_FLOAT_EQ(lamp.spot_exponent, 4.0f);
  const Scene& scene = task->scenes.at(0);
  EXPECT_EQ(scene.mesh.shape, "torus");
  EXPECT_EQ(scene.mesh.rings, 32);
  EXPECT_FLOAT_EQ(scene.mesh.minor, 0.35f);
  EXPECT_FLOAT_EQ(scene.model.scale.y, 0.8f);
  EXPECT_FLOAT_EQ(scene.model.rotate_degrees.x, 40.0f);
  EXPECT_FLOAT_EQ(scene.model.translate.x, 0.4f);
  EXPECT_FLOAT_EQ(scene.camera.eye.y, 1.5f);
  EXPECT_FLOAT_EQ(scene.camera.fov_degrees, 50.0f);
  EXPECT_FLOAT_EQ(scene.material.shininess, 20.0f);
  EXPECT_FLOAT_EQ(scene.material.ks.z, 0.5f);
  EXPECT_EQ(scene.where.line, 26);
}

TEST(SpecTask, InvalidTomlSyntaxNamesFileAndLine) {
  // Line 8 is broken: a value is missing after '='.
  std::string text = kMinimal;
  text.replace(text.find("weight = 3\n"), 11, "weight = \n");
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.file, kSpecPath);
  EXPECT_EQ(problem.where.line, 8);
  EXPECT_GT(problem.where.column, 0);
  EXPECT_NE(problem.message.find("not valid TOML"), std::string::npos) << problem.message;
  EXPECT_EQ(format_problem(problem).rfind(kSpecPath + ":8:", 0), 0u) << format_problem(problem);
}

TEST(SpecTask, UnknownKeyReportsItsLine) {
  // A typo in a multi-line material table: the error is on the misspelt key's line.
  const std::string text = kMinimal +
                           "[scenes.material]\n"     // 20
                           "kd = [0.5, 0.5, 0.5]\n"  // 21
                           "shinyness = 20\n";       // 22
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.line, 22);
  EXPECT_GT(problem.where.column, 0);
  EXPECT_NE(problem.message.find("unknown key 'shinyness'"), std::string::npos) << problem.message;
  EXPECT_NE(problem.message.find("material"), std::string::npos) << problem.message;
  EXPECT_NE(problem.message.find("shininess"), std::string::npos)
      << "the message should list the allowed keys: " << problem.message;
  EXPECT_EQ(format_problem(problem).rfind(kSpecPath + ":22:", 0), 0u) << format_problem(problem);
}

// [score]: all or nothing by default; partial with its scale, each number in its range, the
// scale only with partial credit, and no key but these, each error at its line.
TEST(SpecTask, TheScoreTableChoosesPartialCreditAndItsScale) {
  Result<Task> plain = parse(kMinimal);
  ASSERT_TRUE(plain.has_value()) << format_problem(plain.error());
  EXPECT_EQ(plain->score.credit, Credit::all_or_nothing);
  Result<Task> partial = parse(kMinimal + "[score]\ncredit = \"partial\"\n");
  ASSERT_TRUE(partial.has_value()) << format_problem(partial.error());
  EXPECT_EQ(partial->score.credit, Credit::partial);
  EXPECT_DOUBLE_EQ(partial->score.widely, 0.25);
  EXPECT_DOUBLE_EQ(partial->score.far, 0.5);
  EXPECT_DOUBLE_EQ(partial->score.most, 0.9);
  EXPECT_EQ(partial->score.where.line, 20);
  Result<Task> scaled = parse(kMinimal + "[score]\ncredit = \"partial\"\nwidely = 1\nfar = 10\nmost = 0\n");
  ASSERT_TRUE(scaled.has_value()) << format_problem(scaled.error());
  EXPECT_DOUBLE_EQ(scaled->score.widely, 1.0);
  EXPECT_DOUBLE_EQ(scaled->score.far, 10.0);
  EXPECT_DOUBLE_EQ(scaled->score.most, 0.0);
  Result<Task> stated = parse(kMinimal + "[score]\ncredit = \"all_or_nothing\"\n");
  ASSERT_TRUE(stated.has_value()) << format_problem(stated.error());
  EXPECT_EQ(stated->score.credit, Credit::all_or_nothing);
}

TEST(SpecTask, AScoreTableThatCannotBeMeantIsAnErrorAtItsLine) {
  struct Case {
    std::string lines;  // after [score] at line 20
    int line;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"credit = \"partial\"\nwidley = 0.5\n", 22,
       "unknown key 'widley' in [score] (expected one of: credit, widely, far, most)"},
      {"credit = \"some\"\n", 21, "unknown credit 'some'"},
      {"widely = 0.5\n", 21, "score.widely scales partial credit, and this task gives a wrong term nothing"},
      {"credit = \"all_or_nothing\"\nmost = 0.5\n", 22, "set credit = \"partial\" or leave it out"},
      {"credit = \"partial\"\nwidely = 0\n", 22, "score.widely is 0, but must be above 0"},
      {"credit = \"partial\"\nwidely = 1.5\n", 22, "score.widely is 1.5, but must be between 0 and 1"},
      {"credit = \"partial\"\nfar = 0\n", 22, "score.far is 0, but must be above 0"},
      {"credit = \"partial\"\nfar = 11\n", 22, "score.far is 11, but must be between 0 and 10"},
      {"credit = \"partial\"\nmost = 1\n", 22, "score.most is 1, but must be below 1"},
      {"credit = \"partial\"\nmost = -0.1\n", 22, "score.most is -0.1, but must be between 0 and 1"},
      {"credit = \"partial\"\nfar = \"far\"\n", 22, "score.far must be a number"},
  };
  for (const Case& c : cases) {
    const Problem problem = parse_error(kMinimal + "[score]\n" + c.lines);
    EXPECT_EQ(problem.where.line, c.line) << c.lines << format_problem(problem);
    EXPECT_NE(problem.message.find(c.says), std::string::npos) << c.lines << problem.message;
  }
}

TEST(SpecTask, UnknownTopLevelKeyIsAnError) {
  const Problem problem = parse_error("resolutoin = 64\n" + kMinimal);
  EXPECT_EQ(problem.where.line, 1);
  EXPECT_NE(problem.message.find("unknown key 'resolutoin'"), std::string::npos) << problem.message;
}

TEST(SpecTask, WrongTypeStringForNumber) {
  const Problem problem = parse_error("max_score = \"ten\"\n" + kMinimal);
  EXPECT_EQ(format_problem(problem), location(1, 13) + "max_score must be a number");
}

TEST(SpecTask, WrongTypeStringForWholeNumber) {
  const Problem problem = parse_error("resolution = 64.5\n" + kMinimal);
  EXPECT_EQ(problem.where.line, 1);
  EXPECT_NE(problem.message.find("resolution must be a whole number"), std::string::npos) << problem.message;
}

TEST(SpecTask, SceneNamingUndefinedLight) {
  std::string text = kMinimal;
  text.replace(text.find("lights = [\"key\"]"), 16, "lights = [\"kye\"]");
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.line, 19);
  EXPECT_EQ(problem.where.column, 10);  // the list
  EXPECT_NE(problem.message.find("'kye'"), std::string::npos) << problem.message;
  EXPECT_NE(problem.message.find("scene 'sphere'"), std::string::npos) << problem.message;
  EXPECT_NE(problem.message.find("[lights] does not define"), std::string::npos) << problem.message;
}

TEST(SpecTask, UnknownMeshShape) {
  std::string text = kMinimal;
  text.replace(text.find("shape = \"sphere\""), 16, "shape = \"cone\"");
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.line, 18);
  EXPECT_EQ(problem.where.column, 18);  // the value "cone"
  EXPECT_NE(problem.message.find("unknown mesh shape 'cone'"), std::string::npos) << problem.message;
  EXPECT_NE(problem.message.find("torus"), std::string::npos) << problem.message;
}

TEST(SpecTask, MissingFilesTable) {
  std::string text = kMinimal;
  text.erase(text.find("[files]"),
             std::string("[files]\nvertex = \"mini_vert.glsl\"\nfragment = \"mini_frag.glsl\"\n").size());
  const Problem problem = parse_error(text);
  // A missing table still names a place: the top of the file.
  EXPECT_EQ(format_problem(problem), location(1, 1) + "the task file needs the key 'files'");
}

TEST(SpecTask, MissingFragmentFileKey) {
  std::string text = kMinimal;
  text.erase(text.find("fragment = "), std::string("fragment = \"mini_frag.glsl\"\n").size());
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.line, 2);  // the [files] table
  EXPECT_NE(problem.message.find("[files] needs the key 'fragment'"), std::string::npos) << problem.message;
}

TEST(SpecTask, NegativeColour) {
  std::string text = kMinimal;
  text.replace(text.find("ambient = [0.25"), 15, "ambient = [-0.25");
  const Problem problem = parse_error(text);
  EXPECT_EQ(format_problem(problem), location(14, 11) + "light 'key'.ambient must not be negative");
}

TEST(SpecTask, NegativeMaterialColour) {
  const Problem problem = parse_error(kMinimal + "material = { kd = [0.5, -0.1, 0.5] }\n");  // 20
  EXPECT_EQ(problem.where.line, 20);
  EXPECT_NE(problem.message.find("material.kd must not be negative"), std::string::npos) << problem.message;
}

TEST(SpecTask, ZeroModelScale) {
  const Problem problem = parse_error(kMinimal + "model = { scale = [1.0, 0.0, 1.0] }\n");  // 20
  EXPECT_EQ(problem.where.line, 20);
  EXPECT_EQ(problem.where.column, 19);  // the list
  EXPECT_NE(problem.message.find("model.scale must not be zero"), std::string::npos) << problem.message;
}

TEST(SpecTask, ASceneMaySetItsOwnResolutionWhichScalesWithTheTasks) {
  Result<Task> task = parse(kMinimal + "resolution = 64\n");  // 20, in the scene
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  const Scene& scene = task->scenes.at(0);
  EXPECT_EQ(scene.resolution, 64);
  EXPECT_EQ(scene_resolution(*task, scene, 128), 64);   // the task's own resolution
  EXPECT_EQ(scene_resolution(*task, scene, 256), 128);  // --resolution 256: in proportion
  EXPECT_EQ(scene_resolution(*task, scene, 100), 50);
  EXPECT_EQ(scene_resolution(*task, scene, 16), 16);  // never below 16
  Scene plain = scene;
  plain.resolution = 0;
  EXPECT_EQ(scene_resolution(*task, plain, 96), 96);
}

TEST(SpecTask, ASceneResolutionOutOfRangeNamesItsLine) {
  const Problem problem = parse_error(kMinimal + "resolution = 8\n");  // 20
  EXPECT_EQ(problem.where.line, 20);
  EXPECT_NE(problem.message.find("scene 'sphere'.resolution"), std::string::npos) << problem.message;
  EXPECT_NE(problem.message.find("16"), std::string::npos) << problem.message;
}

TEST(SpecTask, TheMemoryNeededCountsEachScenesOwnResolution) {
  // Grading needs about 1 GB plus 400 bytes per pixel and setup (core/limits.h): one setup at
  // 2048 px is 2.7 GB, more than 2 GB; the same scene at a sixteenth of the task's resolution
  // (512 px when graded at 2048) is 1.1 GB.
  Result<Task> task = parse(kMinimal);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  const std::size_t two_gb = std::size_t{2} << 30;
  const Result<void> fits = check_memory(*task, 2048, two_gb);
  ASSERT_FALSE(fits.has_value());
  EXPECT_NE(fits.error().message.find("at 2048 px"), std::string::npos) << fits.error().message;
  EXPECT_EQ(format_problem(fits.error()), fits.error().message);  // in no file
  task->scenes[0].resolution = 32;
  EXPECT_TRUE(check_memory(*task, 2048, two_gb).has_value());
}

TEST(SpecTask, DuplicateSceneNames) {
  const std::string text = kMinimal +
                           "[[scenes]]\n"                   // 20
                           "name = \"sphere\"\n"            // 21
                           "mesh = { shape = \"cube\" }\n"  // 22
                           "lights = [\"key\"]\n";          // 23
  const Problem problem = parse_error(text);
  EXPECT_EQ(format_problem(problem), location(21, 8) + "a second scene is named 'sphere'");
}

TEST(SpecTask, PointLightGivenDirection) {
  const std::string text = kHead +
                           "[lights.bulb]\n"                 // 11
                           "type = \"point\"\n"              // 12
                           "position = [1.0, 2.0, 3.0]\n"    // 13
                           "direction = [0.0, 0.0, -1.0]\n"  // 14
                           "diffuse = [1.0, 1.0, 1.0]\n"     // 15
                           "[[scenes]]\n"
                           "name = \"sphere\"\n"
                           "mesh = { shape = \"sphere\" }\n"
                           "lights = [\"bulb\"]\n";
  const Problem problem = parse_error(text);
  EXPECT_EQ(format_problem(problem), location(14, 13) + "a point light has no direction");
}

TEST(SpecTask, PointLightWithPositionParses) {
  const std::string text = kHead +
                           "[lights.bulb]\n"
                           "type = \"point\"\n"
                           "position = [1.0, 2.0, 3.0]\n"
                           "diffuse = [1.0, 1.0, 1.0]\n"
                           "[[scenes]]\n"
                           "name = \"sphere\"\n"
                           "mesh = { shape = \"sphere\" }\n"
                           "lights = [\"bulb\"]\n";
  Result<Task> task = parse(text);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(task->lights.at(0).lights.at(0).kind, LightKind::point);
  EXPECT_FLOAT_EQ(task->lights.at(0).lights.at(0).position.y, 2.0f);
}

TEST(SpecTask, DirectionalLightWithoutDirection) {
  std::string text = kMinimal;
  text.erase(text.find("direction = "), std::string("direction = [-1.0, -0.8, -1.0]\n").size());
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.line, 11);  // the [lights.key] table
  EXPECT_NE(problem.message.find("needs the key 'direction'"), std::string::npos) << problem.message;
}

TEST(SpecTask, UnknownTerm) {
  std::string text = kMinimal;
  text.replace(text.find("[terms.diffuse]"), 15, "[terms.difuse]");
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.line, 9);
  EXPECT_NE(problem.message.find("unknown term 'difuse'"), std::string::npos) << problem.message;
}

TEST(SpecTask, ReferenceFolderMustExist) {
  std::string text = kMinimal;
  text.replace(text.find("reference/phong"), 15, "reference/nowhere");
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.line, 6);
  EXPECT_EQ(problem.where.column, 10);
  EXPECT_NE(problem.message.find("does not exist"), std::string::npos) << problem.message;
}

TEST(SpecTask, ToleranceOutOfRange) {
  std::string text = kMinimal;
  text.replace(text.find("weight = 7\n"), 11, "weight = 7\nabsolute = 2\n");  // 11
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.line, 11);
  EXPECT_NE(problem.message.find("terms.diffuse.absolute is 2, but must be between 0 and 1"),
            std::string::npos)
      << problem.message;
}

TEST(SpecTask, LoadTaskOfMissingFile) {
  const std::string path = std::string(GRADER_SOURCE_DIR) + "/tasks/phong/no-such-task.toml";
  Result<Task> task = load_task(path);
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error().where.file, path);
  EXPECT_NE(task.error().message.find("the task file does not exist"), std::string::npos)
      << task.error().message;
}

class SpecShippedTask : public ::testing::TestWithParam<const char*> {};

TEST_P(SpecShippedTask, Loads) {
  const std::string name = GetParam();
  const std::string path = std::string(GRADER_SOURCE_DIR) + "/tasks/" + name + "/task.toml";
  Result<Task> task = load_task(path);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(task->name, name);
  EXPECT_EQ(task->spec_path, path);
  EXPECT_EQ(task->vertex_file, name + "_vert.glsl");
  EXPECT_EQ(task->fragment_file, name + "_frag.glsl");
  EXPECT_TRUE(std::filesystem::is_directory(task->reference_dir)) << task->reference_dir;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(task->reference_dir) / task->fragment_file));
  EXPECT_NE(task->judged(Term::ambient), nullptr);
  EXPECT_FALSE(task->lights.empty());
  EXPECT_FALSE(task->scenes.empty());
  for (const Scene& scene : task->scenes) {
    EXPECT_FALSE(scene.lights.empty()) << scene.name;
    for (const std::string& light : scene.lights) EXPECT_NE(task->light(light), nullptr) << light;
  }
  EXPECT_FALSE(task->interface.required_uniforms.empty());
}

INSTANTIATE_TEST_SUITE_P(SpecTask, SpecShippedTask, ::testing::Values("ambient", "diffuse", "phong"));

TEST(SpecTask, ShippedPhongJudgesFourTerms) {
  Result<Task> task = load_task(std::string(GRADER_SOURCE_DIR) + "/tasks/phong/task.toml");
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  ASSERT_EQ(task->terms.size(), 4u);
  for (Term term : {Term::geometry, Term::ambient, Term::diffuse, Term::specular})
    EXPECT_NE(task->judged(term), nullptr) << term_name(term);
  EXPECT_EQ(task->judged(Term::emission), nullptr);
  EXPECT_DOUBLE_EQ(task->judged(Term::geometry)->weight, 0.0);
  EXPECT_NE(task->light("back"), nullptr);
  // The hard cases of the tolerance model are shipped with it.
  for (const char* light : {"behind", "grazing"}) EXPECT_NE(task->light(light), nullptr) << light;
  std::vector<std::string> scenes;
  for (const spec::Scene& scene : task->scenes) scenes.push_back(scene.name);
  for (const char* scene :
       {"sharp-highlight", "grazing-plane", "tiny-far", "huge-mirrored", "degenerate-mesh"})
    EXPECT_NE(std::find(scenes.begin(), scenes.end(), scene), scenes.end()) << scene;
}

TEST(SpecTask, ShippedPhongTermsInReportOrder) {
  // Geometry first, then the lighting terms as the lecture orders them: what reports list.
  Result<Task> phong = load_task(std::string(GRADER_SOURCE_DIR) + "/tasks/phong/task.toml");
  ASSERT_TRUE(phong.has_value()) << format_problem(phong.error());
  ASSERT_EQ(phong->terms.size(), 4u);
  EXPECT_EQ(phong->terms[0].term, Term::geometry);
  EXPECT_EQ(phong->terms[1].term, Term::ambient);
  EXPECT_EQ(phong->terms[2].term, Term::diffuse);
  EXPECT_EQ(phong->terms[3].term, Term::specular);
}

TEST(SpecTask, TermOrderDoesNotDependOnKeyNames) {
  // [terms.specular] before [terms.emission] before [terms.ambient] in the file.
  std::string text = kMinimal;
  text.replace(text.find("[terms.ambient]"), 15, "[terms.specular]\nweight = 1\n[terms.emission]");
  text.replace(text.find("[terms.diffuse]"), 15, "[terms.ambient]");
  Result<Task> task = parse(text);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  ASSERT_EQ(task->terms.size(), 3u);
  EXPECT_EQ(task->terms[0].term, Term::ambient);
  EXPECT_EQ(task->terms[1].term, Term::specular);
  EXPECT_EQ(task->terms[2].term, Term::emission);
}

TEST(SpecTask, TermNamesRoundTrip) {
  for (Term term : {Term::ambient, Term::diffuse, Term::specular, Term::emission, Term::geometry})
    EXPECT_EQ(parse_term(term_name(term)), term);
  EXPECT_FALSE(parse_term("shininess").has_value());
  EXPECT_STREQ(light_kind_name(LightKind::spot), "spot");
}

}  // namespace
}  // namespace grader::spec

namespace grader::spec {
namespace {

TEST(SpecTask, SensitivityIsSetPerTaskAndOverriddenPerTerm) {
  const std::string text = kHead +
                           "[tolerance]\n"
                           "sensitivity_degrees = 0.25\n"
                           "sensitivity = 2.0\n"
                           "[terms.specular]\n"
                           "weight = 4\n"
                           "sensitivity_degrees = 1.5\n"
                           "sensitivity = 0\n" +
                           kLight + kScene;
  Result<Task> task = parse(text);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_FLOAT_EQ(task->tolerance.sensitivity_degrees, 0.25f);
  EXPECT_FLOAT_EQ(task->tolerance.sensitivity, 2.0f);
  const JudgedTerm* diffuse = task->judged(Term::diffuse);
  const JudgedTerm* specular = task->judged(Term::specular);
  ASSERT_NE(diffuse, nullptr);
  ASSERT_NE(specular, nullptr);
  EXPECT_FLOAT_EQ(diffuse->tolerance.sensitivity_degrees, 0.25f);  // inherits [tolerance]
  EXPECT_FLOAT_EQ(diffuse->tolerance.sensitivity, 2.0f);
  EXPECT_FLOAT_EQ(specular->tolerance.sensitivity_degrees, 1.5f);  // its own
  EXPECT_FLOAT_EQ(specular->tolerance.sensitivity, 0.0f);          // 0 turns it off
}

TEST(SpecTask, SensitivityDefaultsWhenNotGiven) {
  Result<Task> task = parse(kMinimal);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_FLOAT_EQ(task->tolerance.sensitivity_degrees, 0.5f);
  EXPECT_FLOAT_EQ(task->tolerance.sensitivity, 1.0f);
  EXPECT_FLOAT_EQ(task->judged(Term::ambient)->tolerance.sensitivity_degrees, 0.5f);
}

TEST(SpecTask, SensitivityOutOfRangeNamesTheKey) {
  const Problem p = parse_error(kHead + "[terms.specular]\nsensitivity_degrees = 45\n" + kLight + kScene);
  EXPECT_NE(p.message.find("terms.specular.sensitivity_degrees"), std::string::npos) << p.message;
  const Problem q = parse_error(kHead + "[tolerance]\nsensitivity = -1\n" + kLight + kScene);
  EXPECT_NE(q.message.find("tolerance.sensitivity"), std::string::npos) << q.message;
}

}  // namespace
}  // namespace grader::spec

namespace grader::spec {
namespace {

// The declared interface: every name the grader sets, the space, the model.
TEST(SpecInterface, ReadsStructMembersLightListsLocationsWorldSpaceAndTheModel) {
  Result<Task> task = load_task(std::string(GRADER_SOURCE_DIR) + "/tests/data/course-world/task.toml");
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  const Interface& in = task->interface;
  EXPECT_EQ(in.space, Space::world);
  EXPECT_EQ(in.output, "outColour");
  EXPECT_EQ(in.light_slots, 2);
  ASSERT_NE(in.find(Role::kd), nullptr);
  EXPECT_EQ(in.find(Role::kd)->name, "material.diffuse");
  EXPECT_EQ(in.find(Role::light_position, 0)->name, "uLamp.position");
  EXPECT_EQ(in.find(Role::light_position, 1), nullptr);  // "": the sun has no position
  EXPECT_EQ(in.find(Role::light_direction, 1)->name, "uSun.direction");
  EXPECT_EQ(in.find_name("uEye")->role, Role::camera_position);
  EXPECT_EQ(in.position.location, 0);
  EXPECT_EQ(in.normal.location, 1);
  EXPECT_TRUE(in.position.name.empty());
  EXPECT_FALSE(in.shared_light_colour());
  EXPECT_EQ(task->model.highlight, Highlight::blinn);
  EXPECT_TRUE(task->model.attenuation);
  EXPECT_FALSE(task->model.headlight);
  const LightSetup* both = task->light("both");
  ASSERT_NE(both, nullptr);
  ASSERT_EQ(both->lights.size(), 2u);
  EXPECT_EQ(both->lights[0].kind, LightKind::point);
  EXPECT_FLOAT_EQ(both->lights[0].attenuation.y, 0.09f);
  EXPECT_EQ(both->lights[1].kind, LightKind::directional);
  EXPECT_EQ(task->light("lamp")->lights.size(), 1u);
}

TEST(SpecInterface, OneLightColourIsReadIntoEveryTerm) {
  Result<Task> task = load_task(std::string(GRADER_SOURCE_DIR) + "/tests/data/course-colour/task.toml");
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_TRUE(task->interface.shared_light_colour());
  const Light& key = task->light("key")->lights.at(0);
  EXPECT_FLOAT_EQ(key.ambient.y, 0.85f);
  EXPECT_FLOAT_EQ(key.diffuse.y, 0.85f);
  EXPECT_FLOAT_EQ(key.specular.y, 0.85f);
}

// kMinimal with its interface changed: the problem, which must be at the line of `at`.
Problem interface_problem(const std::string& from, const std::string& to, const std::string& at) {
  std::string interface = kInterface;
  const auto found = interface.find(from);
  EXPECT_NE(found, std::string::npos) << from;
  if (found != std::string::npos) interface.replace(found, from.size(), to);
  const std::string text = kMinimal + interface;
  Result<Task> task = parse_task(text, kSpecPath);
  EXPECT_FALSE(task.has_value()) << "accepted: " << to;
  if (task.has_value()) return {};
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find(at)), '\n');
  EXPECT_EQ(task.error().where.line, line) << format_problem(task.error());
  return task.error();
}

TEST(SpecInterface, EachMistakeInTheDeclarationIsNamedAtItsLine) {
  EXPECT_NE(interface_problem("kd = ", "kdd = ", "kdd = ").message.find("unknown role 'kdd'"),
            std::string::npos);
  EXPECT_NE(
      interface_problem("ks = \"uKs\"", "ks = \"uKa\"", "ks = ").message.find("'uKa' is declared twice"),
      std::string::npos);
  EXPECT_NE(interface_problem("ka = \"uKa\"", "ka = [\"uKa\", \"uKa2\"]", "ka = ")
                .message.find("is one value, not one per light"),
            std::string::npos);
  EXPECT_NE(interface_problem("light_ambient = \"uLightAmbient\"", "light_ambient = [\"uA0\", \"uA1\"]",
                              "light_diffuse = ")
                .message.find("names 1 light, but other per-light roles name 2"),
            std::string::npos);
  // A role the model needs: the directional light of kMinimal needs its direction (or a light
  // position, which a vec4 gives with w = 0).
  EXPECT_NE(interface_problem("light_direction = \"uLightDirection\"\nlight_position = \"uLightPosition\"\n",
                              "", "[interface.uniforms]")
                .message.find("needs 'light_direction' (light 'key' has a directional light)"),
            std::string::npos);
  EXPECT_NE(interface_problem("[model]\nlighting = \"phong\"", "[model]\nlighting = \"toon\"", "lighting = ")
                .message.find("unknown lighting 'toon'"),
            std::string::npos);
  EXPECT_NE(interface_problem("position = \"aPosition\"", "position = 3.5", "position = 3.5")
                .message.find("a name or a location"),
            std::string::npos);
}

TEST(SpecInterface, LightsMustFitTheDeclaredInterfaceAndModel) {
  // An attenuation the model does not apply, at the light.
  std::string faded = kMinimal;
  const std::string directional = "type = \"directional\"", direction = "direction = [-1.0, -0.8, -1.0]";
  faded.replace(faded.find(directional), directional.size(), "type = \"point\"");
  faded.replace(faded.find(direction), direction.size(),
                "position = [1.0, 1.0, 2.0]\nattenuation = [1, 0.1, 0]");
  Problem p = parse_error(faded);
  EXPECT_EQ(p.where.line, 11);
  EXPECT_NE(p.message.find("does not say attenuation = true"), std::string::npos) << p.message;
  // A colour where each term has its own intensity.
  p = parse_error(kHead + kLight + "colour = [1, 1, 1]\n" + kScene);
  EXPECT_NE(p.message.find("needs the role light_colour"), std::string::npos) << p.message;
  // Two lights where the interface names one.
  const std::string two = kHead +
                          "[[lights.key]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n"
                          "[[lights.key]]\ntype = \"directional\"\ndirection = [0, -1, 0]\n" +
                          kScene;
  p = parse_error(two);
  EXPECT_NE(p.message.find("a light setup has 2 lights, but the per-light roles"), std::string::npos)
      << p.message;
  // No [interface] at all: nothing is assumed.
  p = parse_task(kMinimal, kSpecPath).error();
  EXPECT_NE(p.message.find("needs the key 'interface'"), std::string::npos) << p.message;
}

}  // namespace
}  // namespace grader::spec

namespace grader::spec {
namespace {

// Parses a whole task file's text (its own interface) that must fail and returns the problem.
Problem parse_error_of(const std::string& text) {
  Result<Task> task = parse_task(text, kSpecPath);
  EXPECT_FALSE(task.has_value()) << "the task file was accepted";
  if (task.has_value()) return {};
  return task.error();
}

// kMinimal's lines with a key added to [files], after its fragment line (line 5).
std::string with_files_key(const std::string& line) {
  std::string text = kMinimal;
  const std::string fragment = "fragment = \"mini_frag.glsl\"\n";
  text.replace(text.find(fragment), fragment.size(), fragment + line);
  return text;
}

// [files] glsl: the version and profile every file names; 330 core when the file says nothing.
TEST(SpecGlsl, TheVersionAndProfileAreRead) {
  Result<Task> plain = parse(kMinimal);
  ASSERT_TRUE(plain.has_value()) << format_problem(plain.error());
  EXPECT_EQ(plain->glsl.number, 330);
  EXPECT_FALSE(plain->glsl.es);
  Result<Task> desktop = parse(with_files_key("glsl = \"410 core\"\n"));
  ASSERT_TRUE(desktop.has_value()) << format_problem(desktop.error());
  EXPECT_EQ(desktop->glsl.number, 410);
  EXPECT_FALSE(desktop->glsl.es);
  EXPECT_EQ(desktop->glsl.where.line, 5);
  EXPECT_EQ(glsl_spelling(desktop->glsl), "410 core");
  Result<Task> es = parse(with_files_key("glsl = \"300 es\"\n"));
  ASSERT_TRUE(es.has_value()) << format_problem(es.error());
  EXPECT_EQ(es->glsl.number, 300);
  EXPECT_TRUE(es->glsl.es);
  EXPECT_EQ(glsl_spelling(es->glsl), "300 es");
  for (const char* core : {"330 core", "400 core", "420 core", "430 core", "440 core", "450 core"}) {
    Result<Task> task = parse(with_files_key("glsl = \"" + std::string(core) + "\"\n"));
    ASSERT_TRUE(task.has_value()) << core << ": " << format_problem(task.error());
    EXPECT_EQ(glsl_spelling(task->glsl), core);
  }
}

TEST(SpecGlsl, AVersionTheGraderDoesNotCompileIsAnErrorAtItsLineNamingTheChoices) {
  for (const char* other : {"460 core", "330 compatibility", "310 es"}) {
    SCOPED_TRACE(other);
    const Problem problem = parse_error(with_files_key("glsl = \"" + std::string(other) + "\"\n"));
    EXPECT_EQ(format_problem(problem),
              location(5, 8) + "files.glsl is '" + other +
                  "', which the grader does not compile: choose \"330 core\", \"400 core\" to \"450 core\", "
                  "or \"300 es\"");
  }
  const Problem number = parse_error(with_files_key("glsl = 410\n"));
  EXPECT_EQ(number.where.line, 5);
}

// An interface of these uniforms in `space`, with the position and normal attributes and a
// Phong model with `model` lines added: appended to kHead's, a light setup's and kScene's lines.
std::string interface_of(const std::string& uniforms, const std::string& model = "",
                         const std::string& space = "view") {
  return "[interface]\nspace = \"" + space + "\"\n[interface.uniforms]\n" + uniforms +
         "[interface.attributes]\nposition = \"aPosition\"\nnormal = \"aNormal\"\n"
         "[model]\nlighting = \"phong\"\n" +
         model;
}

// The line of the first `at` in `text`, counted from 1.
int line_of(const std::string& text, const std::string& at) {
  const std::size_t found = text.find(at);
  EXPECT_NE(found, std::string::npos) << at;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(found), '\n'));
}

const std::string kWorldUniforms =
    "normal_matrix = \"uNormalMatrix\"\n"
    "ka = \"uKa\"\n"
    "kd = \"uKd\"\n"
    "light_ambient = \"uLightAmbient\"\n"
    "light_diffuse = \"uLightDiffuse\"\n"
    "light_direction = \"uLightDirection\"\n";

// A model-view-projection matrix alone places and projects the object: in world space, beside
// the model matrix, no projection or model-view matrix is needed.
TEST(SpecInterface, AModelViewProjectionMatrixAlonePlacesAWorldSpaceTask) {
  Result<Task> task = parse_task(
      kMinimal +
          interface_of("model_view_projection = \"MVP\"\nmodel = \"uModel\"\n" + kWorldUniforms, "", "world"),
      kSpecPath);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  const Interface& in = task->interface;
  EXPECT_EQ(in.space, Space::world);
  ASSERT_NE(in.find(Role::model_view_projection), nullptr);
  EXPECT_EQ(in.find(Role::model_view_projection)->name, "MVP");
  EXPECT_EQ(in.find(Role::projection), nullptr);
  EXPECT_EQ(in.find(Role::model_view), nullptr);
  EXPECT_EQ(in.find(Role::view), nullptr);
}

// In view space the positions and normals are turned by the model-view matrix, which a
// model-view-projection matrix does not give.
TEST(SpecInterface, AModelViewProjectionMatrixAloneDoesNotLightInViewSpace) {
  const std::string text = kMinimal + interface_of("model_view_projection = \"MVP\"\n" + kWorldUniforms);
  const Problem problem = parse_error_of(text);
  EXPECT_EQ(problem.where.line, line_of(text, "[interface.uniforms]"));
  EXPECT_NE(problem.message.find("needs 'model_view' (this task lights in view space, where positions and "
                                 "normals are turned by it)"),
            std::string::npos)
      << problem.message;
  // Beside it, the model-view matrix is enough.
  Result<Task> task = parse_task(
      kMinimal + interface_of("model_view_projection = \"MVP\"\nmodel_view = \"uMV\"\n" + kWorldUniforms),
      kSpecPath);
  EXPECT_TRUE(task.has_value()) << format_problem(task.error());
}

// A view-projection matrix places the object beside the model matrix, and not without it.
TEST(SpecInterface, AViewProjectionMatrixPlacesTheObjectWithTheModelMatrix) {
  Result<Task> task = parse_task(
      kMinimal +
          interface_of("view_projection = \"u_viewProjection\"\nmodel = \"u_world\"\n" + kWorldUniforms, "",
                       "world"),
      kSpecPath);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  ASSERT_NE(task->interface.find(Role::view_projection), nullptr);
  EXPECT_EQ(task->interface.find(Role::view_projection)->name, "u_viewProjection");
  EXPECT_EQ(task->interface.find(Role::model)->name, "u_world");
  const std::string alone =
      kMinimal + interface_of("view_projection = \"u_viewProjection\"\n" + kWorldUniforms, "", "world");
  const Problem problem = parse_error_of(alone);
  EXPECT_EQ(problem.where.line, line_of(alone, "[interface.uniforms]"));
  EXPECT_NE(problem.message.find("needs 'model_view', both 'model' and 'view', 'model_view_projection', or "
                                 "'view_projection' with 'model', so that the object can be placed"),
            std::string::npos)
      << problem.message;
}

const std::string kIntensityUniforms =
    "projection = \"ProjectionMatrix\"\n"
    "model_view = \"ModelViewMatrix\"\n"
    "ka = \"Material.Ka\"\n"
    "kd = \"Material.Kd\"\n"
    "light_ambient = \"Light.La\"\n"
    "light_intensity = \"Light.L\"\n"
    "light_position = \"Light.Position\"\n";

const std::string kIntensityLight =
    "[lights.key]\n"                    // 11
    "type = \"directional\"\n"          // 12
    "direction = [-1.0, -0.8, -1.0]\n"  // 13
    "ambient = [0.25, 0.25, 0.3]\n"     // 14
    "intensity = [0.9, 0.85, 0.8]\n";   // 15

// light_intensity: a light gives its ambient intensity and one intensity, read into the diffuse
// and the specular ones; its direction comes from the (vec4) light position.
TEST(SpecInterface, OneIntensityForDiffuseAndSpecularIsReadIntoBoth) {
  Result<Task> task =
      parse_task(kHead + kIntensityLight + kScene + interface_of(kIntensityUniforms), kSpecPath);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  const Interface& in = task->interface;
  EXPECT_EQ(in.find(Role::light_intensity)->name, "Light.L");
  EXPECT_FALSE(in.shared_light_colour());
  EXPECT_TRUE(in.shares_intensity(Term::diffuse));
  EXPECT_FALSE(in.shares_intensity(Term::ambient));
  const Light& key = task->light("key")->lights.at(0);
  EXPECT_EQ(key.ambient, glm::vec3(0.25f, 0.25f, 0.3f));
  EXPECT_EQ(key.diffuse, glm::vec3(0.9f, 0.85f, 0.8f));
  EXPECT_EQ(key.specular, glm::vec3(0.9f, 0.85f, 0.8f));
}

TEST(SpecInterface, ALightsDiffuseBesideOneIntensityIsAnErrorAtItsLine) {
  // kLight gives ambient (line 14) and diffuse (line 15).
  const Problem diffuse = parse_error_of(kMinimal + interface_of(kIntensityUniforms));
  EXPECT_EQ(diffuse.where.line, 15);
  EXPECT_EQ(diffuse.where.column, 11);
  EXPECT_NE(diffuse.message.find("give the light's ambient and intensity, not its diffuse"),
            std::string::npos)
      << diffuse.message;
  const Problem colour = parse_error_of(kHead + kIntensityLight + "colour = [1, 1, 1]\n" + kScene +
                                        interface_of(kIntensityUniforms));
  EXPECT_EQ(colour.where.line, 16);
  EXPECT_NE(colour.message.find("not its colour"), std::string::npos) << colour.message;
  // An intensity where each term has its own.
  const Problem per_term = parse_error_of(kHead + kIntensityLight + kScene + kInterface);
  EXPECT_EQ(per_term.where.line, 15);
  EXPECT_NE(per_term.message.find("needs the role light_intensity in [interface.uniforms]"),
            std::string::npos)
      << per_term.message;
}

TEST(SpecInterface, OneIntensityBesideALightColourOrADiffuseIntensityIsAnError) {
  const std::string with_colour =
      kHead + kIntensityLight + kScene + interface_of(kIntensityUniforms + "light_colour = \"Light.C\"\n");
  const Problem colour = parse_error_of(with_colour);
  EXPECT_EQ(colour.where.line, line_of(with_colour, "[interface.uniforms]"));
  EXPECT_NE(colour.message.find("has both light_colour (one colour for every term) and light_intensity"),
            std::string::npos)
      << colour.message;
  const std::string with_diffuse =
      kHead + kIntensityLight + kScene + interface_of(kIntensityUniforms + "light_diffuse = \"Light.Ld\"\n");
  const Problem diffuse = parse_error_of(with_diffuse);
  EXPECT_EQ(diffuse.where.line, line_of(with_diffuse, "[interface.uniforms]"));
  EXPECT_NE(
      diffuse.message.find("has both light_intensity (one intensity for the diffuse and specular terms) "
                           "and light_diffuse: choose one of the two"),
      std::string::npos)
      << diffuse.message;
}

// light_count: one int for the whole setup, not one per light.
TEST(SpecInterface, ALightCountIsOneValue) {
  Result<Task> task = parse_task(kMinimal + interface_of("projection = \"uP\"\nmodel_view = \"uMV\"\n" +
                                                         kWorldUniforms + "light_count = \"numused\"\n"),
                                 kSpecPath);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  ASSERT_NE(task->interface.find(Role::light_count), nullptr);
  EXPECT_EQ(task->interface.find(Role::light_count)->name, "numused");
  EXPECT_EQ(task->interface.light_slots, 1);  // no light slot of its own
  EXPECT_NE(
      interface_problem("ka = \"uKa\"", "ka = \"uKa\"\nlight_count = [\"n0\", \"n1\"]", "light_count = ")
          .message.find("'light_count' is one value, not one per light"),
      std::string::npos);
}

// [model] ambient = "material": ka alone, once, so no light's ambient intensity is needed.
TEST(SpecModel, AnAmbientOfTheMaterialNeedsNoLightAmbient) {
  const std::string uniforms =
      "projection = \"uP\"\nmodel_view = \"uMV\"\nka = \"uKa\"\nkd = \"uKd\"\n"
      "light_diffuse = \"uLightDiffuse\"\nlight_direction = \"uLightDirection\"\n";
  Result<Task> material =
      parse_task(kMinimal + interface_of(uniforms, "ambient = \"material\"\n"), kSpecPath);
  ASSERT_TRUE(material.has_value()) << format_problem(material.error());
  EXPECT_FALSE(material->model.ambient_per_light);
  // Per light, the default, it is needed.
  const std::string per_light = kMinimal + interface_of(uniforms);
  const Problem problem = parse_error_of(per_light);
  EXPECT_EQ(problem.where.line, line_of(per_light, "[interface.uniforms]"));
  EXPECT_NE(problem.message.find("needs 'light_ambient' (the task judges the ambient term)"),
            std::string::npos)
      << problem.message;
  Result<Task> spelt = parse_task(
      kMinimal + interface_of(uniforms + "light_ambient = \"uLightAmbient\"\n", "ambient = \"per_light\"\n"),
      kSpecPath);
  ASSERT_TRUE(spelt.has_value()) << format_problem(spelt.error());
  EXPECT_TRUE(spelt->model.ambient_per_light);
  Result<Task> plain = parse(kMinimal);
  ASSERT_TRUE(plain.has_value()) << format_problem(plain.error());
  EXPECT_TRUE(plain->model.ambient_per_light);
}

TEST(SpecModel, AnAmbientOfTheMaterialCannotBeAttenuated) {
  const std::string text =
      kMinimal + interface_of(kWorldUniforms + "projection = \"uP\"\nmodel_view = \"uMV\"\n",
                              "attenuation = true\nambient_attenuated = true\nambient = \"material\"\n");
  const Problem problem = parse_error_of(text);
  EXPECT_EQ(problem.where.line, line_of(text, "ambient_attenuated = "));
  EXPECT_NE(problem.message.find("an ambient term that no light lights (ambient = \"material\") cannot fade "
                                 "with a light"),
            std::string::npos)
      << problem.message;
  const std::string unknown =
      kMinimal +
      interface_of(kWorldUniforms + "projection = \"uP\"\nmodel_view = \"uMV\"\n", "ambient = \"sky\"\n");
  const Problem choice = parse_error_of(unknown);
  EXPECT_EQ(choice.where.line, line_of(unknown, "ambient = \"sky\""));
  EXPECT_NE(choice.message.find("per_light"), std::string::npos) << choice.message;
  EXPECT_NE(choice.message.find("material"), std::string::npos) << choice.message;
}

// mesh.offset: added to every vertex in object space; none unless given.
TEST(SpecTask, AMeshOffsetIsRead) {
  std::string text = kMinimal;
  const std::string mesh = "mesh = { shape = \"sphere\" }";
  text.replace(text.find(mesh), mesh.size(), "mesh = { shape = \"sphere\", offset = [1.0, -2.0, 3.5] }");
  Result<Task> task = parse(text);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(task->scenes.at(0).mesh.offset, glm::vec3(1.0f, -2.0f, 3.5f));
  Result<Task> plain = parse(kMinimal);
  ASSERT_TRUE(plain.has_value()) << format_problem(plain.error());
  EXPECT_EQ(plain->scenes.at(0).mesh.offset, glm::vec3(0.0f));
  text = kMinimal;
  text.replace(text.find(mesh), mesh.size(), "mesh = { shape = \"sphere\", offset = [1.0, 2.0] }");
  const Problem problem = parse_error(text);
  EXPECT_EQ(problem.where.line, 18);
  EXPECT_NE(problem.message.find("mesh.offset must be a list of three numbers"), std::string::npos)
      << problem.message;
}

// A directional light needs light_direction unless a light position is declared for its slot
// (a vec4 carries it with w = 0): per slot.
TEST(SpecInterface, ADirectionalLightIsPlacedByItsDirectionOrItsSlotsPosition) {
  const std::string two =
      kHead +
      "[[lights.key]]\ntype = \"directional\"\ndirection = [0, 0, -1]\nambient = [0.1, 0.1, 0.1]\n"
      "diffuse = [1, 1, 1]\n"
      "[[lights.key]]\ntype = \"directional\"\ndirection = [0, -1, 0]\nambient = [0.1, 0.1, 0.1]\n"
      "diffuse = [1, 1, 1]\n" +
      kScene;
  const std::string uniforms =
      "projection = \"uP\"\nmodel_view = \"uMV\"\nka = \"uKa\"\nkd = \"uKd\"\n"
      "light_ambient = [\"uA0\", \"uA1\"]\nlight_diffuse = [\"uD0\", \"uD1\"]\n"
      "light_position = [\"uPos0\", \"\"]\n";
  const std::string text = two + interface_of(uniforms);
  const Problem problem = parse_error_of(text);
  EXPECT_EQ(problem.where.line, line_of(text, "[interface.uniforms]"));
  EXPECT_NE(problem.message.find("needs 'light_direction' of light 2 (light 'key' has a directional light)"),
            std::string::npos)
      << problem.message;
  Result<Task> task =
      parse_task(two + interface_of(uniforms + "light_direction = [\"\", \"uDir1\"]\n"), kSpecPath);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  EXPECT_EQ(task->interface.find(Role::light_direction, 0), nullptr);
  EXPECT_EQ(task->interface.find(Role::light_direction, 1)->name, "uDir1");
  // kInterface's one light, without its direction: its position carries it.
  std::string interface = kInterface;
  const std::string direction = "light_direction = \"uLightDirection\"\n";
  interface.erase(interface.find(direction), direction.size());
  Result<Task> positioned = parse_task(kMinimal + interface, kSpecPath);
  EXPECT_TRUE(positioned.has_value()) << format_problem(positioned.error());
}

// Which terms' light intensity is shared with another term: every term's with one light colour;
// the diffuse and specular terms' with one intensity (a uniform or a constant).
TEST(SpecInterface, SharesIntensity) {
  Interface none;
  for (Term term : kLightingTerms) EXPECT_FALSE(none.shares_intensity(term)) << term_name(term);
  Interface colour;
  colour.uniforms.push_back({Role::light_colour, 0, "uLightColor", {}});
  for (Term term : kLightingTerms) EXPECT_TRUE(colour.shares_intensity(term)) << term_name(term);
  Interface held_colour;
  held_colour.constants = {Role::light_colour};
  EXPECT_TRUE(held_colour.shares_intensity(Term::ambient));
  Interface intensity;
  intensity.uniforms.push_back({Role::light_ambient, 0, "Light.La", {}});
  intensity.uniforms.push_back({Role::light_intensity, 0, "Light.L", {}});
  Interface held_intensity;
  held_intensity.constants = {Role::light_intensity};
  for (const Interface* in : {&intensity, &held_intensity}) {
    EXPECT_FALSE(in->shares_intensity(Term::ambient));
    EXPECT_TRUE(in->shares_intensity(Term::diffuse));
    EXPECT_TRUE(in->shares_intensity(Term::specular));
    EXPECT_FALSE(in->shares_intensity(Term::emission));
    EXPECT_FALSE(in->shared_light_colour());
  }
}

// The types beyond a role's own that a uniform may be declared with.
TEST(SpecRoles, TheNewRolesAndTheTypesTheyAccept) {
  EXPECT_TRUE(role_accepts(Role::light_position, "vec3"));
  EXPECT_TRUE(role_accepts(Role::light_position, "vec4"));  // w: point or directional
  EXPECT_FALSE(role_accepts(Role::light_position, "float"));
  EXPECT_FALSE(role_accepts(Role::light_direction, "vec4"));
  EXPECT_TRUE(role_accepts(Role::normal_matrix, "mat3"));
  EXPECT_TRUE(role_accepts(Role::normal_matrix, "mat4"));  // its corner
  EXPECT_FALSE(role_accepts(Role::model_view, "mat3"));
  EXPECT_TRUE(role_accepts(Role::light_intensity, "vec3"));
  EXPECT_TRUE(role_accepts(Role::light_intensity, "vec4"));
  EXPECT_TRUE(role_accepts(Role::light_intensity, "float"));
  EXPECT_TRUE(role_accepts(Role::model_view_projection, "mat4"));
  EXPECT_FALSE(role_accepts(Role::model_view_projection, "mat3"));
  EXPECT_TRUE(role_accepts(Role::view_projection, "mat4"));
  EXPECT_TRUE(role_accepts(Role::light_count, "int"));
  EXPECT_FALSE(role_accepts(Role::light_count, "float"));
  for (const char* name : {"model_view_projection", "view_projection", "light_intensity", "light_count"}) {
    const std::optional<Role> role = parse_role(name);
    ASSERT_TRUE(role.has_value()) << name;
    EXPECT_STREQ(role_info(*role).name, name);
  }
  EXPECT_TRUE(role_info(Role::light_intensity).per_light);
  EXPECT_FALSE(role_info(Role::light_count).per_light);
  EXPECT_FALSE(role_info(Role::model_view_projection).per_light);
  EXPECT_FALSE(role_info(Role::view_projection).per_light);
}

}  // namespace
}  // namespace grader::spec
