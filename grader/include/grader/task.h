// A task: plain data read from tasks/<name>/task.toml (spec/task.h reads it). It says which files a
// submission holds, which uniforms it must use, the scenes and light setups to render, which terms are
// judged, with their tolerances and score weights. Nothing here renders or judges.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

#include "grader/problem.h"

namespace grader::spec {

// What the report judges. The first four are the lighting components of docs/tasks.md section 1.
enum class Term { ambient, diffuse, specular, emission, geometry };
inline constexpr Term kLightingTerms[] = {Term::ambient, Term::diffuse, Term::specular, Term::emission};
const char* term_name(Term term);
std::optional<Term> parse_term(const std::string& name);

// One scene under one of its light setups, by the names the task file gives them. It is spelled
// "scene/light" by setup_label alone (empty for no setup), for the reports and the feedback;
// nothing splits it.
struct SetupName {
  std::string scene;
  std::string light;
  bool empty() const { return scene.empty() && light.empty(); }
  friend bool operator==(const SetupName&, const SetupName&) = default;
};
std::string setup_label(const SetupName& name);

// A headlight sits at the camera and follows it: a point light at the eye that no uniform places
// (the course framework's default shader, and assignments lit from the viewer).
enum class LightKind { directional, point, spot, headlight };
const char* light_kind_name(LightKind kind);

struct MeshSpec {
  std::string shape = "sphere";  // sphere | cube | plane | torus | obj
  int slices = 48, stacks = 24;  // sphere
  int divisions = 8;             // plane
  float major = 0.7f, minor = 0.3f;
  int rings = 48, sides = 24;  // torus
  std::string file;            // obj: resolved path
  // Added to every vertex in object space: a mesh far from its own origin (as many modelled
  // files are), which the scene's model transform may bring back into view.
  glm::vec3 offset{0.0f};
  SourceLoc where;
};

// Applied to the mesh in this order: scale, rotate about X then Y then Z, translate.
struct Transform {
  glm::vec3 scale{1.0f};
  glm::vec3 rotate_degrees{0.0f};
  glm::vec3 translate{0.0f};
};

struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 4.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_degrees = 40.0f;
  float near_plane = 0.1f;
  float far_plane = 100.0f;
};

struct Material {
  glm::vec3 ka{0.0f}, kd{0.0f}, ks{0.0f}, ke{0.0f};
  float shininess = 32.0f;
  // The object's colour, which multiplies every term (the lecture's `(ambient + diffuse +
  // specular) * objectColor`): a term's coefficient is then its strength times this colour. 1
  // for a task whose coefficients are colours of their own.
  glm::vec3 colour{1.0f};
};

// One light, in world space (the planner converts it to the space the shaders light in).
struct Light {
  LightKind kind = LightKind::directional;
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // along which the light travels (a spot: its axis)
  glm::vec3 position{0.0f};
  // Its intensity per term; a task with one light colour for every term (the light_colour
  // role) gives one `colour`, read into all three.
  glm::vec3 ambient{0.0f}, diffuse{0.0f}, specular{0.0f};
  float spot_cutoff_degrees = 30.0f;
  float spot_exponent = 0.0f;
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  // constant, linear, quadratic: 1 / (c + l d + q d^2)
  std::string description;                  // in plain words, for people; may be empty
  SourceLoc where;
};

// A light setup: the lights that shine together in one render, one or several, of any types.
struct LightSetup {
  std::string name;
  std::vector<Light> lights;
  // In plain words, for people ("from behind the object, toward the camera"): each light's
  // `description`, joined with "; ". Empty when the task file gives none.
  std::string description;
  SourceLoc where;
};

// The values the grader sets, each a role (docs/tasks.md lists them with their meaning). The
// task file says which GLSL name carries each (Interface); the planner computes the values.
enum class Role {
  projection,       // mat4: view space -> clip space
  view,             // mat4: world space -> view space
  model,            // mat4: object space -> world space
  model_view,       // mat4: object space -> view space
  normal_matrix,    // mat3: object-space normals -> the lighting space
  camera_position,  // vec3: the eye, in the lighting space (view space: the origin)
  ka,
  kd,
  ks,
  ke,             // vec3: the material's coefficients per term (ke: emission); a float where
                  // the framework gives a scalar strength (set to the first channel)
  shininess,      // float: the specular exponent
  object_colour,  // vec3: the object's colour, which multiplies every term
  light_ambient,  // vec3, per light: its intensity for each term
  light_diffuse,
  light_specular,
  light_colour,          // vec3, per light: one colour for every term
  light_position,        // vec3, per light: a point or spot light's position
  light_direction,       // vec3, per light: the way a directional light travels
  spot_direction,        // vec3, per light: the way a spot light points
  spot_cos_cutoff,       // float, per light: the cosine of the cone's half angle
  spot_cutoff_degrees,   // float, per light: the cone's half angle in degrees
  spot_exponent,         // float, per light
  attenuation_constant,  // float, per light: c, l and q of 1 / (c + l d + q d^2)
  attenuation_linear,
  attenuation_quadratic,
  model_view_projection,  // mat4: object space -> clip space (projection * view * model)
  view_projection,        // mat4: world space -> clip space (projection * view)
  light_intensity,        // vec3, per light: one intensity for the diffuse and specular terms,
                          // beside light_ambient (the textbook's La and L)
  light_count,            // int: how many lights the setup has (a loop over a light array)
};

struct RoleInfo {
  Role role;
  const char* name;  // as the task file spells it
  const char* type;  // GLSL type
  bool per_light;
  std::optional<Term> term;  // the lighting term whose coefficient or intensity it is
};
// Every role, in the order above.
const std::vector<RoleInfo>& roles();
const RoleInfo& role_info(Role role);
// Whether a uniform declared with this GLSL type can carry the role: its own type, a vec4
// for a colour (a coefficient, the object's colour or a light's intensity; the grader sets w =
// 1), as a framework that declares `uniform vec4 uColor` does, or a float for a coefficient or
// a light's intensity (a scalar strength such as `uniform float uAmbientStrength`: the grader
// sets the first channel, and the task gives grey values).
bool role_accepts(Role role, const std::string& glsl_type);
std::optional<Role> parse_role(const std::string& name);

// The space the shaders light in: view space (the camera at the origin, lights and normals
// turned with the camera) or world space (lights as the scene places them, a camera position).
enum class Space { view, world };

// One declared uniform: the GLSL name (a plain uniform, a struct member "mat.kd", an array
// element "lights[1].position") that carries a role, for one light when the role is per light.
struct UniformBinding {
  Role role = Role::projection;
  int light = 0;
  std::string name;
  SourceLoc where;
};

// A vertex attribute the grader feeds: by the name the shaders declare, or by its location.
struct AttributeBinding {
  std::string name;
  int location = -1;  // >= 0: fed at this location, whatever its name
  SourceLoc where;

  bool declared() const { return location >= 0 || !name.empty(); }
};

// What the grader can feed a vertex shader, as the task file's [interface.attributes] names it.
enum class Attribute { position, normal, texcoord, tangent };
// "position", "normal", "texcoord", "tangent"
const char* attribute_key(Attribute a);

// A uniform no role covers that the task sets to one value in every setup ([interface.fixed]): a
// light count, a switch such as enablelighting, a strength the assignment fixes.
struct FixedUniform {
  std::string name;
  std::variant<float, int, bool, glm::vec3> value;  // for a float, an int, a bool, a vec3
  SourceLoc where;
};
// "float", "int", "bool", "vec3": the GLSL type a fixed value is for.
const char* fixed_type(const FixedUniform& f);

// What the shaders and the grader agree on: read from the task file's [interface].
struct Interface {
  Space space = Space::view;
  std::vector<UniformBinding> uniforms;
  int light_slots = 0;  // how many lights the per-light roles name (a setup may use fewer)
  // The position and the normal are always fed; texture coordinates and tangents where the task
  // declares them (the course's framework feeds aTexCoord).
  AttributeBinding position, normal, texcoord, tangent;
  std::string output;  // the colour output's name; empty: the fragment shader's only output
  std::vector<std::string> required_uniforms;  // declared names a submission must use
  std::vector<FixedUniform> fixed;             // set to the same value in every setup
  // Roles whose value the reference holds as a constant in its shader rather than reading a
  // uniform ([interface] constants: the slides' `float specularStrength = 0.5;`, a white light):
  // the task file still gives the value, for the oracle, and it is the same in every scene.
  std::vector<Role> constants;
  // Of those, the strengths each student picks ([interface] free: "Phong with ka and ks of your
  // choice"): a term whose strength is free is judged up to one factor, fitted, the same in every
  // scene (docs/judging.md section 13); the task's value is the reference's.
  std::vector<Role> free;
  SourceLoc where;

  const UniformBinding* find(Role role, int light = 0) const;
  const AttributeBinding& attribute(Attribute a) const;
  // The attributes the task declares, position and normal first.
  std::vector<Attribute> declared_attributes() const;
  const UniformBinding* find_name(const std::string& name) const;
  // One colour per light for every term (light_colour, a uniform or a constant): isolating a
  // term then zeroes only its coefficient.
  bool shared_light_colour() const;
  bool constant(Role role) const;
  // Whether a term's light intensity is shared with another term (light_colour: every term;
  // light_intensity: diffuse and specular), so isolating the term zeroes its coefficient only.
  bool shares_intensity(Term term) const;
  // Whether each student picks this role's value (it is in `free`).
  bool is_free(Role role) const;
};

// The lighting model the reference implements, declared in [model]: the CPU oracle evaluates
// it, and verify fails on a reference that disagrees with it. The lighting terms summed are
// the judged ones; emission adds ke as it is.
enum class Highlight { phong, blinn };  // pow(r.v, s) or pow(n.h, s)
enum class Shading { fragment, vertex, face };
struct Model {
  bool headlight = false;  // the framework's headlight: kd/4 to kd by |n.v|, nothing else
  Highlight highlight = Highlight::phong;
  bool highlight_gated = true;  // no highlight where n.l <= 0
  Shading shading = Shading::fragment;
  bool attenuation = false;         // point and spot lights fade with distance
  bool ambient_attenuated = false;  // attenuation and the spot factor scale ambient too
  // The ambient term lit by each light (ka times the light's ambient intensity, per light), or
  // the material's ambient alone, once, whatever the lights (`ambient + emission + the lights`).
  bool ambient_per_light = true;
  SourceLoc where;
};

struct Scene {
  std::string name;
  MeshSpec mesh;
  Transform model;
  Camera camera;
  Material material;
  std::vector<std::string> lights;  // names of light setups; each pairing is rendered
  std::string description;          // in plain words, for people; may be empty
  // A hard case (numerical stability: grazing light, huge or tiny scales, degenerate meshes),
  // there to keep correct formulations passing rather than to show mistakes: a report features
  // an ordinary scene where one shows the mistake.
  bool hard = false;
  // The picture's size in pixels, square, when the scene needs another than the task's (a small,
  // far object needs few pixels; a sharp highlight many); 0: the task's resolution. A resolution
  // given on the command line scales it in proportion (spec::scene_resolution).
  int resolution = 0;
  SourceLoc where;
};

// How far a submission's pixel may be from the reference before it counts as wrong.
struct Tolerance {
  float absolute = 3.0f / 255.0f;    // per channel, in display units (1 = full white)
  int edge_radius = 1;               // pixels: a pixel may match a reference neighbour this near
  float max_fail_fraction = 0.002f;  // of the covered pixels, before the term is wrong
  // Numeric sensitivity: the reference is rendered again with the light and the normals turned
  // by this angle (and the exponent changed by this share of itself, in percent), and the
  // tolerance opens by `sensitivity` times the largest change seen. 0 turns it off.
  float sensitivity_degrees = 0.5f;
  float sensitivity = 1.0f;
};

// What an 8-bit display cannot show: no tolerance is tighter than half a step.
inline constexpr float kQuantizationFloor = 0.5f / 255.0f;

// How a wrong term is scored ([score]; docs/judging.md section 9): it earns nothing (today's rule
// and the default), or part of its weight by how widely and how far it is off.
enum class Credit { all_or_nothing, partial };
struct ScoreRule {
  Credit credit = Credit::all_or_nothing;
  // Partial credit: in a setup, the share of the term's pixels beyond tolerance and their mean
  // relative error at which that setup loses everything; and the most a wrong term earns, so
  // that a failing submission never gets full marks.
  double widely = 0.25;
  double far = 0.5;
  double most = 0.9;
  SourceLoc where;
};

struct JudgedTerm {
  Term term;
  double weight = 1.0;
  Tolerance tolerance;
};

// A library mistake: a variant of the reference solution that makes one typical mistake, read
// from tasks/<task>/mistakes/<name>/mistake.toml beside the variant's two shader files.
// A library mistake's free parameter ([parameter] in mistake.toml, docs/tasks.md section 6): a
// macro its shaders use, which the grader defines, so that one mistake stands for its family (an
// angle unit, a scale, which light). A number is fitted anywhere in [low, high]; words are tried
// one by one.
struct MistakeParameter {
  std::string name;                 // the macro: capitals, digits and '_'
  std::vector<std::string> values;  // as GLSL spells them; `grader verify` grades each as the mistake
  std::vector<std::string> labels;  // words only: what each means, for the student (may be empty)
  bool numeric = false;
  double low = 0, high = 0;  // numbers: where a student's value may lie
  SourceLoc where;
};

struct Mistake {
  std::string name;  // the folder's name
  std::string folder;
  std::string code;         // stable, "<term>.<what>"
  std::vector<Term> terms;  // the terms it makes wrong
  std::string message;      // for the student; "{value}" stands for the parameter's value
  std::string hint;
  SourceLoc where;
  std::optional<MistakeParameter> parameter;
};

// Whether a numeric parameter is searched and varied by its logarithm: a range of positive
// numbers at least four times as wide at the top as at the bottom (a unit, a scale).
inline bool searched_by_logarithm(const MistakeParameter& p) { return p.low > 0 && p.high >= 4 * p.low; }
// The value a family is drawn at: `value`, or its first listed value when `value` is empty (a
// tool that names none, as verify's rows of the library do not).
const std::string& parameter_value(const MistakeParameter& parameter, const std::string& value);
// What the student reads for a mistake's parameter value: its label, else the value itself.
std::string parameter_label(const MistakeParameter& parameter, const std::string& value);
// A number as GLSL spells a float (57.29578, 1.0, 2.5e-05).
std::string glsl_float(double value);
// The mistake's text (message or hint) with "{value}" replaced by the value's label.
std::string with_parameter_value(const std::string& text, const Mistake& mistake, const std::string& value);

// The GLSL the course writes: a version and a profile ("#version 410 core", "#version 300 es").
struct GlslVersion {
  int number = 330;  // 330, 400, 410, 420, 430, 440, 450; 300 with es
  bool es = false;
  SourceLoc where;
};
// "330 core", "300 es": as a #version line spells it after the word.
std::string glsl_spelling(const GlslVersion& version);

struct Task {
  std::string name;
  std::string title;
  std::string spec_path;    // the task.toml that was read
  std::string folder;       // its folder
  std::string vertex_file;  // file names inside a submission folder (the reference's, the mistakes')
  std::string fragment_file;
  // Every name a submission's file may have for each stage, the first being the one above: a
  // framework whose stock shaders are default_frag.glsl and whose assignment asks for
  // phong_frag.glsl takes either.
  std::vector<std::string> vertex_names, fragment_names;
  GlslVersion glsl;           // [files] glsl: every file of the task says it in its #version line
  std::string reference_dir;  // resolved
  SourceLoc reference_where;  // where the task file names it
  Interface interface;
  Model model;
  std::vector<JudgedTerm> terms;  // geometry first, then the lighting terms in enum order
  double max_score = 10.0;
  ScoreRule score;  // [score]: how a wrong term is scored
  int resolution = 128;
  Tolerance tolerance;  // defaults for every term
  std::vector<LightSetup> lights;
  std::vector<Scene> scenes;
  std::vector<Mistake> mistakes;  // sorted by name
  // Judge these terms as ones that no uniform switches off although one does (unswitched_terms):
  // their switches stay on, and the terms are told apart as the lecture's style needs. Never
  // read from a task file; for measuring that the ways of judging agree
  // (tests/e2e/slow/base_pass_test.cpp).
  std::vector<Term> judge_as_unswitched;

  const JudgedTerm* judged(Term term) const;
  const LightSetup* light(const std::string& light_name) const;
};

// The material coefficient role of a lighting term (ka for ambient, ...); none for geometry.
std::optional<Role> coefficient_role(Term term);

// A role's value in a material or a light, as three numbers (a float role's on every channel);
// none for a role that neither holds.
std::optional<glm::vec3> material_value(const Material& material, Role role);
std::optional<glm::vec3> light_value(const Light& light, Role role);
// Whether a role can be carried by a float uniform (a scalar strength): every scene's and
// light's value of it is grey; else the problem names the one whose value is not.
Result<void> check_grey(const Task& task, Role role);

// The judged lighting terms that no uniform switches off, in enum order: each one's coefficient
// is a constant of the shader (the lecture's diffuse term, which has no strength of its own; the
// slides' `float ambientStrength = 0.1;`) and one light colour lights every term. They are in
// every render but the dark one; the other terms' renders are judged less the render of them
// together, and that render is split into its terms by moving the light and the eye
// (docs/judging.md section 13).
std::vector<Term> unswitched_terms(const Task& task);
// Of those, the one left when the others are taken out of their render: the only one, or the
// diffuse term among several (the light-independent part and the highlight are what moving the
// light and the eye take out), or the first. Where a strength the task switches is held in the
// shader, its light shows in this term's render.
std::optional<Term> unswitched_term(const Task& task);
// Whether the terms no uniform switches off can be told apart in this task (none or one;
// several, when the light can be moved for a light-independent one and the eye for the
// highlight); else the problem says why not and what to declare.
Result<void> check_unswitched(const Task& task);

// A setup in plain words, from the task file's descriptions: "a rotated sphere; light: from
// exactly behind the object, toward the camera". Empty when the task file describes neither.
std::string describe_setup(const Task& task, const SetupName& name);

}  // namespace grader::spec
