// Reading task.toml with toml++: every node carries its source position, so each error names
// file, line and column. Only the reading (the task's queries are in task.cpp); long because the
// task file has many tables, each read and checked by a function of its own.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include <toml++/toml.h>
#include <glm/geometric.hpp>

#include "core/input_file.h"
#include "core/limits.h"
#include "spec/task.h"

namespace grader::spec {
namespace {

namespace fs = std::filesystem;

// The largest coordinate (positions, translations, scale factors, directions) and the
// largest colour (coefficients, light intensities) a task may give. A kilometre-sized object
// (1e3) and a millimetre one (1e-3) are shipped hard cases; 1e6 leaves squared distances and
// matrix products far inside float range (3.4e38). See docs/tasks.md section 9.
constexpr double kMaxCoordinate = 1e6;
constexpr double kMaxColour = 1e3;

// Thrown inside this file only; parse_task turns it into a Result.
struct SpecError {
  Problem problem;
};

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  SourceLoc where(const toml::node& node) const {
    const toml::source_region& region = node.source();
    return {path_, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
  }
  [[noreturn]] void error(const toml::node& node, const std::string& message) const {
    throw SpecError{{where(node), message}};
  }

  // Every key of `table` must be one of `allowed`: a misspelt key is an error, not ignored.
  void only_keys(const toml::table& table, const std::string& what,
                 std::initializer_list<const char*> allowed) const {
    for (const auto& [key, value] : table) {
      const bool known =
          std::any_of(allowed.begin(), allowed.end(), [&](const char* name) { return key.str() == name; });
      if (known) continue;
      std::string list;
      for (const char* name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
      error(value,
            "unknown key '" + std::string(key.str()) + "' in " + what + " (expected one of: " + list + ")");
    }
  }

  const toml::table& table(const toml::node& node, const std::string& what) const {
    if (const toml::table* t = node.as_table()) return *t;
    error(node, what + " must be a table");
  }

  std::string string(const toml::node& node, const std::string& what) const {
    if (auto value = node.value<std::string>()) {
      if (value->empty()) error(node, what + " must not be empty");
      return *value;
    }
    error(node, what + " must be a string");
  }

  double number(const toml::node& node, const std::string& what) const {
    std::optional<double> value;
    if (node.is_integer())
      value = static_cast<double>(*node.value<std::int64_t>());
    else if (node.is_floating_point())
      value = node.value<double>();
    if (!value) error(node, what + " must be a number");
    if (!std::isfinite(*value)) error(node, what + " must be a finite number");
    return *value;
  }

  double number_in(const toml::node& node, const std::string& what, double low, double high) const {
    const double value = number(node, what);
    if (value < low || value > high) {
      std::ostringstream message;
      message << what << " is " << value << ", but must be between " << low << " and " << high;
      error(node, message.str());
    }
    return value;
  }

  int integer_in(const toml::node& node, const std::string& what, int low, int high) const {
    if (!node.is_integer()) error(node, what + " must be a whole number");
    const auto value = *node.value<std::int64_t>();
    if (value < low || value > high)
      error(node, what + " is " + std::to_string(value) + ", but must be between " + std::to_string(low) +
                      " and " + std::to_string(high));
    return static_cast<int>(value);
  }

  // Three numbers, each between -limit and limit. Every vector of a task is bounded so that
  // what the grader derives from it (matrices, light vectors, squared distances, sums of
  // terms) stays finite in the 32-bit floats the GPU computes with: a number finite as a
  // double, such as 1e39, is not finite as a float.
  glm::vec3 vec3(const toml::node& node, const std::string& what, double limit = kMaxCoordinate,
                 double low = -kMaxCoordinate) const {
    const toml::array* array = node.as_array();
    if (array == nullptr || array->size() != 3)
      error(node, what + " must be a list of three numbers, like [0.5, 0.5, 0.5]");
    glm::vec3 out;
    for (int i = 0; i < 3; ++i) {
      const toml::node& item = (*array)[static_cast<std::size_t>(i)];
      const double value = number(item, what);
      if (value > limit || value < low) {
        std::ostringstream message;
        message << what << " has " << value << ", but each of its numbers must be ";
        if (low == std::numeric_limits<double>::lowest())
          message << "at most " << limit;
        else
          message << "between " << low << " and " << limit;
        error(item, message.str());
      }
      out[i] = static_cast<float>(value);
    }
    return out;
  }

  // A colour: three numbers, or one for a grey (a scalar strength, the same on every channel).
  glm::vec3 colour(const toml::node& node, const std::string& what) const {
    if (node.is_number()) {
      const float grey = static_cast<float>(number_in(node, what, 0.0, kMaxColour));
      return glm::vec3(grey);
    }
    // No lower bound here: a negative colour gets its own message below.
    glm::vec3 out = vec3(node, what, kMaxColour, std::numeric_limits<double>::lowest());
    for (int i = 0; i < 3; ++i)
      if (out[i] < 0.0f) error(node, what + " must not be negative");
    return out;
  }

  glm::vec3 nonzero(const toml::node& node, const std::string& what) const {
    glm::vec3 out = vec3(node, what);
    if (out.x == 0.0f && out.y == 0.0f && out.z == 0.0f) error(node, what + " must not be the zero vector");
    return out;
  }

  bool boolean(const toml::node& node, const std::string& what) const {
    if (auto value = node.value<bool>()) return *value;
    error(node, what + " must be true or false");
  }

  // One of `choices`, by the name the string at `node` gives (`what` names it in messages); an
  // unknown name is an error at it: "unknown <noun> '<name>' <choose>".
  template <typename E>
  E choice(const toml::node& node, const std::string& what, const char* noun, const char* choose,
           std::initializer_list<std::pair<const char*, E>> choices) const {
    const std::string name = string(node, what);
    for (const auto& [key, value] : choices)
      if (name == key) return value;
    error(node, std::string("unknown ") + noun + " '" + name + "' " + choose);
  }

  std::vector<std::string> strings(const toml::node& node, const std::string& what) const {
    const toml::array* array = node.as_array();
    if (array == nullptr) error(node, what + " must be a list of strings");
    std::vector<std::string> out;
    for (const toml::node& item : *array) out.push_back(string(item, what));
    return out;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The node under key, never null: a missing key is an error at the table. A pointer, not a
// reference: GCC 14's -Wdangling-reference takes a reference returned by a call that was given a
// temporary (the std::string what) for one into that temporary.
const toml::node* required(const Reader& reader, const toml::table& table, const char* key,
                           const std::string& what) {
  if (const toml::node* node = table.get(key)) return node;
  reader.error(table, what + " needs the key '" + key + "'");
}

Tolerance read_tolerance(const Reader& r, const toml::table& t, Tolerance base, const std::string& what) {
  if (auto* n = t.get("absolute"))
    base.absolute = static_cast<float>(r.number_in(*n, what + ".absolute", 0.0, 1.0));
  if (auto* n = t.get("edge_radius")) base.edge_radius = r.integer_in(*n, what + ".edge_radius", 0, 8);
  if (auto* n = t.get("max_fail_fraction"))
    base.max_fail_fraction = static_cast<float>(r.number_in(*n, what + ".max_fail_fraction", 0.0, 1.0));
  if (auto* n = t.get("sensitivity_degrees"))
    base.sensitivity_degrees = static_cast<float>(r.number_in(*n, what + ".sensitivity_degrees", 0.0, 10.0));
  if (auto* n = t.get("sensitivity"))
    base.sensitivity = static_cast<float>(r.number_in(*n, what + ".sensitivity", 0.0, 10.0));
  return base;
}

MeshSpec read_mesh(const Reader& r, const toml::node& node, const fs::path& base_dir) {
  MeshSpec mesh;
  mesh.where = r.where(node);
  const toml::table& t = r.table(node, "mesh");
  r.only_keys(t, "mesh",
              {"shape", "slices", "stacks", "divisions", "major", "minor", "rings", "sides", "file", "offset"});
  if (auto* n = t.get("offset")) mesh.offset = r.vec3(*n, "mesh.offset");
  mesh.shape = r.string(*required(r, t, "shape", "mesh"), "mesh.shape");
  const std::set<std::string> shapes = {"sphere", "cube", "plane", "torus", "obj"};
  if (!shapes.contains(mesh.shape))
    r.error(*t.get("shape"),
            "unknown mesh shape '" + mesh.shape + "' (choose sphere, cube, plane, torus or obj)");
  if (auto* n = t.get("slices")) mesh.slices = r.integer_in(*n, "mesh.slices", 3, 1024);
  if (auto* n = t.get("stacks")) mesh.stacks = r.integer_in(*n, "mesh.stacks", 2, 1024);
  if (auto* n = t.get("divisions")) mesh.divisions = r.integer_in(*n, "mesh.divisions", 1, 1024);
  if (auto* n = t.get("rings")) mesh.rings = r.integer_in(*n, "mesh.rings", 3, 1024);
  if (auto* n = t.get("sides")) mesh.sides = r.integer_in(*n, "mesh.sides", 3, 1024);
  if (auto* n = t.get("major")) mesh.major = static_cast<float>(r.number_in(*n, "mesh.major", 1e-6, 1e6));
  if (auto* n = t.get("minor")) mesh.minor = static_cast<float>(r.number_in(*n, "mesh.minor", 1e-6, 1e6));
  if (mesh.shape == "obj") {
    const toml::node& file = *required(r, t, "file", "an obj mesh");
    mesh.file = (base_dir / r.string(file, "mesh.file")).lexically_normal().string();
  } else if (t.get("file")) {
    r.error(*t.get("file"), "mesh.file is only for shape = \"obj\"");
  }
  return mesh;
}

Transform read_transform(const Reader& r, const toml::node& node) {
  Transform model;
  const toml::table& t = r.table(node, "model");
  r.only_keys(t, "model", {"scale", "rotate", "translate"});
  if (auto* n = t.get("scale")) {
    model.scale = r.vec3(*n, "model.scale");
    for (int i = 0; i < 3; ++i)
      if (std::abs(model.scale[i]) < 1e-6f)
        r.error(*n, "model.scale must not be zero along any axis (the normal matrix would not exist)");
  }
  if (auto* n = t.get("rotate")) model.rotate_degrees = r.vec3(*n, "model.rotate", 3600.0, -3600.0);
  if (auto* n = t.get("translate")) model.translate = r.vec3(*n, "model.translate");
  return model;
}

Camera read_camera(const Reader& r, const toml::node& node) {
  Camera camera;
  const toml::table& t = r.table(node, "camera");
  r.only_keys(t, "camera", {"eye", "target", "up", "fov", "near", "far"});
  if (auto* n = t.get("eye")) camera.eye = r.vec3(*n, "camera.eye");
  if (auto* n = t.get("target")) camera.target = r.vec3(*n, "camera.target");
  if (auto* n = t.get("up")) camera.up = r.nonzero(*n, "camera.up");
  if (auto* n = t.get("fov")) camera.fov_degrees = static_cast<float>(r.number_in(*n, "camera.fov", 1, 170));
  if (auto* n = t.get("near"))
    camera.near_plane = static_cast<float>(r.number_in(*n, "camera.near", 1e-6, 1e6));
  if (auto* n = t.get("far")) camera.far_plane = static_cast<float>(r.number_in(*n, "camera.far", 1e-6, 1e9));
  if (camera.far_plane <= camera.near_plane) r.error(node, "camera.far must be beyond camera.near");
  const glm::vec3 forward = camera.target - camera.eye;
  if (glm::vec3(0) == forward) r.error(node, "camera.eye and camera.target must differ");
  const glm::vec3 side = glm::cross(forward, camera.up);
  if (side == glm::vec3(0)) r.error(node, "camera.up must not point along the viewing direction");
  return camera;
}

Material read_material(const Reader& r, const toml::node& node) {
  Material material;
  const toml::table& t = r.table(node, "material");
  r.only_keys(t, "material", {"ka", "kd", "ks", "ke", "shininess", "colour"});
  if (auto* n = t.get("colour")) material.colour = r.colour(*n, "material.colour");
  if (auto* n = t.get("ka")) material.ka = r.colour(*n, "material.ka");
  if (auto* n = t.get("kd")) material.kd = r.colour(*n, "material.kd");
  if (auto* n = t.get("ks")) material.ks = r.colour(*n, "material.ks");
  if (auto* n = t.get("ke")) material.ke = r.colour(*n, "material.ke");
  if (auto* n = t.get("shininess"))
    material.shininess = static_cast<float>(r.number_in(*n, "material.shininess", 1.0, 1e6));
  return material;
}

// How a task's lights give their intensities: one per term; one colour for every term
// (light_colour); or an ambient one and one for the diffuse and specular terms (light_intensity).
enum class LightColours { per_term, one_colour, ambient_and_intensity };

LightColours light_colours(const Interface& in) {
  if (in.shared_light_colour()) return LightColours::one_colour;
  if (in.shares_intensity(Term::diffuse)) return LightColours::ambient_and_intensity;
  return LightColours::per_term;
}

// One light of a setup: `colour` with one light colour for every term; `ambient` and
// `intensity` with one intensity for diffuse and specular; otherwise its intensity per term.
Light read_light(const Reader& r, const std::string& what, const toml::node& node, LightColours colours) {
  Light light;
  light.where = r.where(node);
  const toml::table& t = r.table(node, what);
  r.only_keys(t, what,
              {"type", "direction", "position", "ambient", "diffuse", "specular", "colour", "intensity",
               "cutoff", "exponent", "attenuation", "description"});
  if (auto* n = t.get("description")) light.description = r.string(*n, what + ".description");
  light.kind = r.choice<LightKind>(*required(r, t, "type", what), what + ".type", "light type",
                                   "(choose directional, point, spot or headlight)",
                                   {{"directional", LightKind::directional},
                                    {"point", LightKind::point},
                                    {"spot", LightKind::spot},
                                    {"headlight", LightKind::headlight}});

  const bool headlight = light.kind == LightKind::headlight;
  const bool needs_direction = light.kind == LightKind::directional || light.kind == LightKind::spot;
  const bool needs_position = light.kind == LightKind::point || light.kind == LightKind::spot;
  if (needs_direction)
    light.direction = r.nonzero(*required(r, t, "direction", what), what + ".direction");
  else if (t.get("direction"))
    r.error(*t.get("direction"), headlight ? "a headlight shines from the camera: it has no direction"
                                           : "a point light has no direction");
  if (needs_position)
    light.position = r.vec3(*required(r, t, "position", what), what + ".position");
  else if (t.get("position"))
    r.error(*t.get("position"), headlight ? "a headlight sits at the camera: it has no position"
                                          : "a directional light has no position (give its direction)");
  if (colours != LightColours::ambient_and_intensity && t.get("intensity"))
    r.error(*t.get("intensity"),
            "one intensity for the diffuse and specular terms needs the role light_intensity in "
            "[interface.uniforms]");
  if (colours == LightColours::ambient_and_intensity) {
    for (const char* key : {"diffuse", "specular", "colour"})
      if (t.get(key))
        r.error(*t.get(key), std::string("this task has one intensity for the diffuse and specular terms "
                                         "(light_intensity in [interface.uniforms]): give the light's "
                                         "ambient and intensity, not its ") +
                                 key);
    if (auto* n = t.get("ambient")) light.ambient = r.colour(*n, what + ".ambient");
    if (auto* n = t.get("intensity")) light.diffuse = light.specular = r.colour(*n, what + ".intensity");
  } else if (colours == LightColours::one_colour) {
    for (const char* key : {"ambient", "diffuse", "specular"})
      if (t.get(key))
        r.error(*t.get(key), std::string("this task has one light colour for every term (light_colour in "
                                         "[interface.uniforms]): give the light's colour, not its ") +
                                 key + " intensity");
    if (auto* n = t.get("colour"))
      light.ambient = light.diffuse = light.specular = r.colour(*n, what + ".colour");
  } else {
    if (t.get("colour"))
      r.error(*t.get("colour"),
              "this task gives each term its own light intensity (ambient, diffuse, specular); a single "
              "colour needs the role light_colour in [interface.uniforms]");
    if (auto* n = t.get("ambient")) light.ambient = r.colour(*n, what + ".ambient");
    if (auto* n = t.get("diffuse")) light.diffuse = r.colour(*n, what + ".diffuse");
    if (auto* n = t.get("specular")) light.specular = r.colour(*n, what + ".specular");
  }
  if (light.kind == LightKind::spot) {
    if (auto* n = t.get("cutoff"))
      light.spot_cutoff_degrees = static_cast<float>(r.number_in(*n, what + ".cutoff", 0.0, 90.0));
    if (auto* n = t.get("exponent"))
      light.spot_exponent = static_cast<float>(r.number_in(*n, what + ".exponent", 0.0, 1e4));
  } else {
    for (const char* key : {"cutoff", "exponent"})
      if (t.get(key)) r.error(*t.get(key), std::string("only a spot light has a ") + key);
  }
  if (auto* n = t.get("attenuation")) {
    if (light.kind == LightKind::directional)
      r.error(*n, "a directional light is infinitely far: it has no attenuation");
    if (headlight) r.error(*n, "a headlight is at the eye: the grader gives it no attenuation");
    light.attenuation = r.vec3(*n, what + ".attenuation", 1e6, 0.0);
    if (light.attenuation.x <= 0.0f)
      r.error(*n, what +
                      ".attenuation's constant part (its first number) must be above 0, so that the light "
                      "stays finite on the light itself");
  }
  return light;
}

// A light setup: one light (a table) or several ([[lights.NAME]], an array of tables).
LightSetup read_light_setup(const Reader& r, const std::string& name, const toml::node& node,
                            LightColours colours) {
  LightSetup setup;
  setup.name = name;
  setup.where = r.where(node);
  const std::string what = "light '" + name + "'";
  if (const toml::array* several = node.as_array()) {
    if (several->empty()) r.error(node, what + " must have at least one light");
    for (std::size_t i = 0; i < several->size(); ++i)
      setup.lights.push_back(read_light(r, what + " (its light " + std::to_string(i + 1) + ")",
                                        *several->get(i), colours));
  } else {
    setup.lights.push_back(read_light(r, what, node, colours));
  }
  for (const Light& light : setup.lights)
    if (!light.description.empty())
      setup.description += (setup.description.empty() ? "" : "; ") + light.description;
  return setup;
}

// Every role's name, for messages that list them.
std::string role_list() {
  std::string list;
  for (const RoleInfo& info : roles()) list += (list.empty() ? "" : ", ") + std::string(info.name);
  return list;
}

// [interface.uniforms]: role = "name", or a list of names, one per light, for a per-light role.
void read_uniforms(const Reader& r, const toml::table& t, Interface& in) {
  const toml::node& uniforms_node = *required(r, t, "uniforms", "[interface]");
  const toml::table& uniforms = r.table(uniforms_node, "[interface.uniforms]");
  // Each role's names, by light.
  std::vector<std::pair<const RoleInfo*, const toml::node*>> per_light;
  auto declare = [&](Role role, int light, const toml::node& name_node) {
    UniformBinding binding{role, light,
                           r.string(name_node, "interface.uniforms." + std::string(role_info(role).name)),
                           r.where(name_node)};
    if (const UniformBinding* earlier = in.find_name(binding.name))
      r.error(name_node, "'" + binding.name + "' is declared twice: for " + role_info(role).name +
                             " here and for " + role_info(earlier->role).name + " at line " +
                             std::to_string(earlier->where.line) + " (one GLSL name carries one value)");
    in.uniforms.push_back(std::move(binding));
  };
  for (const auto& [key, value] : uniforms) {
    const std::string name(key.str());
    const std::optional<Role> role = parse_role(name);
    if (!role)
      r.error(value, "unknown role '" + name + "' in [interface.uniforms] (the roles: " + role_list() + ")");
    const RoleInfo& info = role_info(*role);
    if (const toml::array* names = value.as_array()) {
      if (!info.per_light)
        r.error(value, "'" + name + "' is one value, not one per light: give one GLSL name, not a list");
      if (names->empty()) r.error(value, "'" + name + "' must name at least one GLSL uniform");
      // "" for a light that has none (a directional light has no position).
      for (std::size_t i = 0; i < names->size(); ++i)
        if (names->get(i)->value<std::string>() != std::string())
          declare(*role, static_cast<int>(i), *names->get(i));
      in.light_slots = std::max(in.light_slots, static_cast<int>(names->size()));
    } else {
      declare(*role, 0, value);
      if (info.per_light) in.light_slots = std::max(in.light_slots, 1);
    }
    if (info.per_light) per_light.emplace_back(&info, &value);
  }
  // Every per-light role names every light.
  for (const auto& [info, value] : per_light) {
    const int count = value->as_array() ? static_cast<int>(value->as_array()->size()) : 1;
    if (count != in.light_slots)
      r.error(*value, std::string("'") + info->name + "' names " + std::to_string(count) + " light" +
                          (count == 1 ? "" : "s") + ", but other per-light roles name " +
                          std::to_string(in.light_slots) + ": give every per-light role one name per light");
  }
  if (in.find(Role::light_intensity) && in.shared_light_colour())
    r.error(uniforms_node,
            "[interface.uniforms] has both light_colour (one colour for every term) and light_intensity "
            "(one for the diffuse and specular terms): keep the one the course framework sets");
  for (Role pair : {Role::light_diffuse, Role::light_specular})
    if (in.find(Role::light_intensity) && in.find(pair))
      r.error(uniforms_node, std::string("[interface.uniforms] has both light_intensity (one intensity for the "
                                         "diffuse and specular terms) and ") +
                                 role_info(pair).name + ": choose one of the two");
  for (Role pair : {Role::light_ambient, Role::light_diffuse, Role::light_specular})
    if (in.shared_light_colour() && in.find(pair))
      r.error(uniforms_node,
              std::string("[interface.uniforms] has both light_colour (one colour for every term) "
                          "and ") +
                  role_info(pair).name + ": choose one colour or one intensity per term");
}

// [interface.attributes]: each attribute the grader feeds, by name or by location; the
// position and the normal always.
void read_attributes(const Reader& r, const toml::table& t, Interface& in) {
  const toml::node& attributes_node = *required(r, t, "attributes", "[interface]");
  const toml::table& attributes = r.table(attributes_node, "[interface.attributes]");
  r.only_keys(attributes, "[interface.attributes]", {"position", "normal", "texcoord", "tangent"});
  auto attribute = [&](const char* key, bool needed) {
    AttributeBinding binding;
    const toml::node* n = needed ? required(r, attributes, key, "[interface.attributes]") : attributes.get(key);
    if (n == nullptr) return binding;
    binding.where = r.where(*n);
    if (n->is_integer())
      binding.location = r.integer_in(*n, std::string("interface.attributes.") + key, 0, 15);
    else
      binding.name = r.string(*n, std::string("interface.attributes.") + key + " (a name or a location)");
    return binding;
  };
  in.position = attribute("position", true);
  in.normal = attribute("normal", true);
  in.texcoord = attribute("texcoord", false);
  in.tangent = attribute("tangent", false);
  // Two attributes fed at one location or to one name: the second would overwrite the first.
  const std::vector<Attribute> declared = in.declared_attributes();
  for (std::size_t i = 0; i < declared.size(); ++i)
    for (std::size_t j = i + 1; j < declared.size(); ++j) {
      const AttributeBinding& a = in.attribute(declared[i]);
      const AttributeBinding& b = in.attribute(declared[j]);
      const std::string pair = std::string("the ") + attribute_key(declared[i]) + " and the " + attribute_key(declared[j]);
      if (a.location >= 0 && a.location == b.location)
        r.error(*attributes.get(attribute_key(declared[j])), pair + " cannot share a location");
      if (!a.name.empty() && a.name == b.name)
        r.error(*attributes.get(attribute_key(declared[j])), pair + " cannot share a name");
    }
}

// A list of role names under `key` of [interface], each parsed (an unknown one is an error at
// its item) and handed to `take` with its item and name.
template <typename Take>
void each_role(const Reader& r, const toml::table& t, const char* key, const Take& take) {
  const toml::node* list = t.get(key);
  if (list == nullptr) return;
  const std::vector<std::string> names = r.strings(*list, std::string("interface.") + key);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const toml::node& item = *list->as_array()->get(i);
    const std::optional<Role> role = parse_role(names[i]);
    if (!role)
      r.error(item,
              "unknown role '" + names[i] + "' in interface." + key + " (the roles: " + role_list() + ")");
    take(item, names[i], *role);
  }
}

// [interface] constants (the roles the reference holds in its shader: the task file gives their
// values all the same) and free (of those, the strengths each student picks).
void read_constant_roles(const Reader& r, const toml::table& t, Interface& in) {
  each_role(r, t, "constants", [&](const toml::node& item, const std::string& name, Role role) {
    const RoleInfo& info = role_info(role);
    const bool holdable = info.term.has_value() || role == Role::light_colour || role == Role::light_intensity ||
                          role == Role::object_colour ||
                          role == Role::attenuation_constant || role == Role::attenuation_linear ||
                          role == Role::attenuation_quadratic || role == Role::spot_exponent;
    if (!holdable)
      r.error(item, "'" + name +
                        "' cannot be a constant of the shader: the grader moves the object, the camera and "
                        "the lights between scenes, so it must set it");
    if (in.find(role) != nullptr)
      r.error(item, "'" + name + "' is in [interface.uniforms] already: a role is a uniform or a constant");
    if (in.constant(role)) r.error(item, "'" + name + "' is listed twice");
    in.constants.push_back(role);
  });
  each_role(r, t, "free", [&](const toml::node& item, const std::string& name, Role role) {
    if (role != Role::ka && role != Role::kd && role != Role::ks && role != Role::ke && role != Role::shininess)
      r.error(item, "'" + name +
                        "' cannot be free: a strength (ka, kd, ks or ke) or the exponent (shininess) is fitted, "
                        "nothing else");
    if (!in.constant(role))
      r.error(item, "'" + name +
                        "' must be among [interface] constants too: a free strength is held in each student's "
                        "shader, and the task's value is the reference's");
    if (in.is_free(role)) r.error(item, "'" + name + "' is listed twice");
    in.free.push_back(role);
  });
}

// [interface] required_uniforms: declared names a submission must use.
void read_required_uniforms(const Reader& r, const toml::table& t, Interface& in) {
  const toml::node* u = t.get("required_uniforms");
  if (u == nullptr) return;
  in.required_uniforms = r.strings(*u, "interface.required_uniforms");
  // A misspelt name would be reported as unused in every submission, the reference too.
  for (std::size_t i = 0; i < in.required_uniforms.size(); ++i)
    if (in.find_name(in.required_uniforms[i]) == nullptr)
      r.error(*u->as_array()->get(i), "'" + in.required_uniforms[i] +
                                          "' is not declared in [interface.uniforms], so the grader never "
                                          "sets it");
}

// [interface.fixed]: uniforms no role covers, set to one value in every setup: a bool (true), an
// int (3), a float (0.5) or a vec3 ([1.0, 0.5, 0.0]).
void read_fixed(const Reader& r, const toml::table& t, Interface& in) {
  const toml::node* f = t.get("fixed");
  if (f == nullptr) return;
  const toml::table& fixed = r.table(*f, "[interface.fixed]");
  for (const auto& [key, value] : fixed) {
    const std::string name(key.str());
    const std::string what = "interface.fixed." + name;
    FixedUniform u;
    u.name = name;
    u.where = r.where(value);
    if (in.find_name(name) != nullptr)
      r.error(value, "'" + name + "' is in [interface.uniforms] already: the grader sets it by its role");
    if (value.is_boolean())
      u.value = *value.value<bool>();
    else if (value.is_integer())
      u.value = r.integer_in(value, what, -1000000, 1000000);
    else if (value.is_floating_point())
      u.value = static_cast<float>(r.number_in(value, what, -kMaxCoordinate, kMaxCoordinate));
    else if (value.is_array())
      u.value = r.vec3(value, what);
    else
      r.error(value, what + " must be true or false, a number, or a list of three numbers");
    in.fixed.push_back(std::move(u));
  }
}

// [interface]: the space the shaders light in, the GLSL name of every value the grader sets
// ([interface.uniforms]), the attributes, the colour output and the uniforms a submission must
// use; the roles the reference holds in its shader, and the values no role covers.
Interface read_interface(const Reader& r, const toml::node& node) {
  Interface in;
  in.where = r.where(node);
  const toml::table& t = r.table(node, "[interface]");
  r.only_keys(
      t, "[interface]",
      {"space", "output", "required_uniforms", "uniforms", "attributes", "fixed", "constants", "free"});
  if (auto* n = t.get("space"))
    in.space = r.choice<Space>(*n, "interface.space", "space", "(choose view or world)",
                               {{"view", Space::view}, {"world", Space::world}});
  if (auto* n = t.get("output")) in.output = r.string(*n, "interface.output");
  read_uniforms(r, t, in);
  read_attributes(r, t, in);
  read_constant_roles(r, t, in);
  read_required_uniforms(r, t, in);
  read_fixed(r, t, in);
  return in;
}

// [model]: the lighting model the reference implements.
Model read_model(const Reader& r, const toml::node& node) {
  Model model;
  model.where = r.where(node);
  const toml::table& t = r.table(node, "[model]");
  r.only_keys(t, "[model]",
              {"lighting", "highlight", "highlight_gated", "shading", "attenuation", "ambient_attenuated",
               "ambient"});
  model.headlight = r.choice<bool>(*required(r, t, "lighting", "[model]"), "model.lighting", "lighting",
                                   "(choose phong: the judged terms of the Phong model summed; or headlight: "
                                   "kd / 4 to kd by |n.v|)",
                                   {{"phong", false}, {"headlight", true}});
  if (auto* n = t.get("highlight"))
    model.highlight = r.choice<Highlight>(*n, "model.highlight", "highlight",
                                          "(choose phong: pow(r.v, s); or blinn: pow(n.h, s))",
                                          {{"phong", Highlight::phong}, {"blinn", Highlight::blinn}});
  if (auto* n = t.get("highlight_gated")) model.highlight_gated = r.boolean(*n, "model.highlight_gated");
  if (auto* n = t.get("shading"))
    model.shading = r.choice<Shading>(
        *n, "model.shading", "shading", "(choose fragment, vertex or face)",
        {{"fragment", Shading::fragment}, {"vertex", Shading::vertex}, {"face", Shading::face}});
  if (auto* n = t.get("attenuation")) model.attenuation = r.boolean(*n, "model.attenuation");
  if (auto* n = t.get("ambient_attenuated"))
    model.ambient_attenuated = r.boolean(*n, "model.ambient_attenuated");
  if (auto* n = t.get("ambient"))
    model.ambient_per_light = r.choice<bool>(
        *n, "model.ambient", "ambient",
        "(choose per_light: ka times each light's ambient intensity; or material: ka alone, once)",
        {{"per_light", true}, {"material", false}});
  if (!model.ambient_per_light && model.ambient_attenuated)
    r.error(*t.get("ambient_attenuated"),
            "an ambient term that no light lights (ambient = \"material\") cannot fade with a light");
  return model;
}

// The judged lighting terms no uniform switches off must be ones the grader can tell apart: one,
// or several when the light can be moved for a light-independent one and the eye for the
// highlight (docs/judging.md section 13).
void check_switches(const Reader& r, const toml::node& uniforms_node, const Task& task) {
  if (const Result<void> told_apart = check_unswitched(task); !told_apart)
    r.error(uniforms_node, told_apart.error().message);
}

// A role the reference holds in its shader has one value, so every scene (for a material's
// role) or light (for a light's) must give the same.
void check_constants(const Task& task) {
  const Interface& in = task.interface;
  for (Role role : in.constants) {
    const char* name = role_info(role).name;
    const Scene* first_scene = nullptr;
    for (const Scene& scene : task.scenes) {
      const std::optional<glm::vec3> v = material_value(scene.material, role);
      if (!v) break;
      if (first_scene == nullptr) first_scene = &scene;
      else if (*v != *material_value(first_scene->material, role))
        throw SpecError{{scene.where, "scene '" + scene.name + "' gives " + name + " another value than scene '" +
                                          first_scene->name + "', but [interface] constants says the reference "
                                          "holds it in its shader: one value for every scene"}};
    }
    const Light* first_light = nullptr;
    for (const LightSetup& setup : task.lights)
      for (const Light& light : setup.lights) {
        const std::optional<glm::vec3> v = light_value(light, role);
        if (!v) break;
        // A fall-off is a point or spot light's; a spot exponent a spot's.
        const bool fades = light.kind == LightKind::point || light.kind == LightKind::spot;
        const bool attenuation = role == Role::attenuation_constant || role == Role::attenuation_linear ||
                                 role == Role::attenuation_quadratic;
        if ((attenuation && !fades) || (role == Role::spot_exponent && light.kind != LightKind::spot)) continue;
        if (first_light == nullptr) first_light = &light;
        else if (*v != *light_value(*first_light, role))
          throw SpecError{{light.where, "light '" + setup.name + "' gives " + name +
                                            " another value than the first light, but [interface] constants "
                                            "says the reference holds it in its shader: one value for every light"}};
      }
  }
}

// The first role the declared model needs that [interface.uniforms] does not declare is an
// error at the table; a light with an attenuation that the model does not apply, at the light.
void check_needed_roles(const Reader& r, const toml::node& uniforms_node, const Task& task) {
  const Interface& in = task.interface;
  if (!in.find(Role::model_view) && !(in.find(Role::model) && in.find(Role::view)) &&
      !in.find(Role::model_view_projection) && !(in.find(Role::view_projection) && in.find(Role::model)))
    r.error(uniforms_node,
            "[interface.uniforms] needs 'model_view', both 'model' and 'view', 'model_view_projection', or "
            "'view_projection' with 'model', so that the object can be placed");
  if (in.find(Role::spot_cos_cutoff) && in.find(Role::spot_cutoff_degrees))
    r.error(uniforms_node,
            "[interface.uniforms] gives the spot cone twice (spot_cos_cutoff and "
            "spot_cutoff_degrees): keep the one the course framework sets");
  std::size_t most_lights = 0;
  for (const LightSetup& setup : task.lights) {
    most_lights = std::max(most_lights, setup.lights.size());
    for (const Light& light : setup.lights)
      if (light.attenuation != glm::vec3(1.0f, 0.0f, 0.0f) && !task.model.attenuation)
        throw SpecError{
            {light.where, "light '" + setup.name +
                              "' has an attenuation, but [model] does not say attenuation = true: the "
                              "reference would be held to a light that does not fade"}};
  }
  if (!task.model.headlight && static_cast<int>(most_lights) > std::max(in.light_slots, 1))
    r.error(uniforms_node, "a light setup has " + std::to_string(most_lights) +
                               " lights, but the per-light roles of [interface.uniforms] name " +
                               std::to_string(in.light_slots) +
                               ": give each one a list of names, one per light");
  for (const NeededRole& needed : needed_roles(task)) {
    if (in.find(needed.role, needed.light) || in.constant(needed.role)) continue;
    if (needed.role == Role::spot_cos_cutoff && in.find(Role::spot_cutoff_degrees, needed.light)) continue;
    const std::string which = needed.light > 0 ? " of light " + std::to_string(needed.light + 1) : "";
    r.error(uniforms_node, std::string("[interface.uniforms] needs '") + role_info(needed.role).name + "'" +
                               which + " (" + needed.why +
                               "): name the GLSL uniform that carries it, or list the role in "
                               "[interface] constants when the reference holds it in its shader");
  }
  check_switches(r, uniforms_node, task);
  check_constants(task);
}

// [files]: one name, or a list of the names a submission's file may have (the first is the
// reference's), for each stage.
std::vector<std::string> read_file_names(const Reader& r, const toml::table& files, const char* key) {
  const toml::node& node = *required(r, files, key, "[files]");
  const std::string what = std::string("files.") + key;
  std::vector<std::string> names =
      node.is_array() ? r.strings(node, what) : std::vector{r.string(node, what)};
  if (names.empty()) r.error(node, what + " must name at least one file");
  for (const std::string& file : names) {
    if (file.empty() || file.find('/') != std::string::npos || file.find('\\') != std::string::npos ||
        file == "." || file == "..")
      r.error(node, "shader file names are plain names inside the submission folder: '" + file + "'");
    if (std::count(names.begin(), names.end(), file) > 1) r.error(node, "'" + file + "' is named twice");
  }
  return names;
}

// [files] glsl: the version and profile every file of the task names in its #version line.
GlslVersion read_glsl(const Reader& r, const toml::node& node) {
  GlslVersion glsl;
  glsl.where = r.where(node);
  const std::string text = r.string(node, "files.glsl");
  static const std::vector<std::pair<std::string, GlslVersion>> known = {
      {"330 core", {330, false, {}}}, {"400 core", {400, false, {}}}, {"410 core", {410, false, {}}},
      {"420 core", {420, false, {}}}, {"430 core", {430, false, {}}}, {"440 core", {440, false, {}}},
      {"450 core", {450, false, {}}}, {"300 es", {300, true, {}}}};
  for (const auto& [spelling, version] : known)
    if (text == spelling) {
      glsl.number = version.number;
      glsl.es = version.es;
      return glsl;
    }
  r.error(node, "files.glsl is '" + text +
                    "', which the grader does not compile: choose \"330 core\", \"400 core\" to \"450 core\", "
                    "or \"300 es\"");
  return glsl;
}

void read_files(const Reader& r, const toml::table& root, Task& task) {
  const toml::table& files = r.table(*required(r, root, "files", "the task file"), "[files]");
  r.only_keys(files, "[files]", {"vertex", "fragment", "glsl"});
  if (auto* n = files.get("glsl")) task.glsl = read_glsl(r, *n);
  task.vertex_names = read_file_names(r, files, "vertex");
  task.fragment_names = read_file_names(r, files, "fragment");
  task.vertex_file = task.vertex_names.front();
  task.fragment_file = task.fragment_names.front();
  for (const std::string& name : task.vertex_names)
    if (std::find(task.fragment_names.begin(), task.fragment_names.end(), name) != task.fragment_names.end())
      r.error(files, "the vertex and fragment files must have different names ('" + name + "' is both)");
}

// [reference]: the folder of the reference solution, which must be there.
void read_reference(const Reader& r, const toml::table& root, const fs::path& base_dir, Task& task) {
  const toml::table& reference = r.table(*required(r, root, "reference", "the task file"), "[reference]");
  r.only_keys(reference, "[reference]", {"folder"});
  const toml::node& folder = *required(r, reference, "folder", "[reference]");
  task.reference_dir = (base_dir / r.string(folder, "reference.folder")).lexically_normal().string();
  // The error_code forms throughout: a path the filesystem refuses (a name too long, a loop of
  // links) is a problem at its line, not an exception.
  std::error_code reference_ec;
  if (!fs::is_directory(task.reference_dir, reference_ec)) {
    // What is there instead, in words: nothing, a file, a named pipe, a link to nowhere.
    std::string kind = not_a_regular_file(task.reference_dir);
    if (kind.empty()) kind = "is a file, not a folder";
    if (const auto at = kind.find(", not a file"); at != std::string::npos) kind.replace(at, 12, ", not a folder");
    r.error(folder, "the reference folder '" + task.reference_dir + "' " + kind);
  }
  task.reference_where = r.where(folder);
}

// [terms]: the judged terms, each with its weight and tolerance (the task's [tolerance] as its
// defaults), geometry first.
void read_terms(const Reader& r, const toml::table& root, Task& task) {
  const toml::table& terms = r.table(*required(r, root, "terms", "the task file"), "[terms]");
  for (const auto& [key, value] : terms) {
    const std::string name(key.str());
    std::optional<Term> term = parse_term(name);
    if (!term)
      r.error(value, "unknown term '" + name + "' (choose ambient, diffuse, specular, emission or geometry)");
    const toml::table& t = r.table(value, "terms." + name);
    r.only_keys(
        t, "terms." + name,
        {"weight", "absolute", "edge_radius", "max_fail_fraction", "sensitivity_degrees", "sensitivity"});
    JudgedTerm judged{*term, 1.0, read_tolerance(r, t, task.tolerance, "terms." + name)};
    if (auto* w = t.get("weight")) judged.weight = r.number_in(*w, "terms." + name + ".weight", 0.0, 1e6);
    task.terms.push_back(judged);
  }
  if (task.terms.empty()) r.error(terms, "[terms] must judge at least one term");
  if (std::all_of(task.terms.begin(), task.terms.end(), [](const JudgedTerm& j) { return j.weight == 0; }))
    r.error(terms,
            "every term has weight 0, so no submission could earn a point: give at least one a weight");
  // Reports list geometry first, then the lighting terms in the order of the lecture.
  const auto rank = [](Term term) { return term == Term::geometry ? -1 : static_cast<int>(term); };
  std::sort(task.terms.begin(), task.terms.end(),
            [&](const JudgedTerm& a, const JudgedTerm& b) { return rank(a.term) < rank(b.term); });
}

// [score]: how a wrong term is scored. all_or_nothing (the default) gives it nothing; partial
// gives it part of its weight by how widely and how far it is off (docs/judging.md section 9),
// with the figures at which a setup loses everything and a cap, which all_or_nothing has no use
// for: given there they would say a scale the report does not apply.
ScoreRule read_score(const Reader& r, const toml::node& node) {
  ScoreRule rule;
  rule.where = r.where(node);
  const toml::table& t = r.table(node, "[score]");
  r.only_keys(t, "[score]", {"credit", "widely", "far", "most"});
  if (auto* n = t.get("credit"))
    rule.credit =
        r.choice<Credit>(*n, "score.credit", "credit",
                         "(choose all_or_nothing: a wrong term earns nothing; or partial: part of its "
                         "weight, by how widely and how far it is off)",
                         {{"all_or_nothing", Credit::all_or_nothing}, {"partial", Credit::partial}});
  for (const char* key : {"widely", "far", "most"})
    if (rule.credit != Credit::partial && t.get(key))
      r.error(*t.get(key),
              std::string("score.") + key +
                  " scales partial credit, and this task gives a wrong term nothing: set credit = "
                  "\"partial\" or leave it out");
  // Each bound is open where the rule would not make sense at it: a share or an error of 0 at
  // which everything is lost, or a wrong term that earns its whole weight.
  const auto open_bound = [&](const char* key, double value, bool above, double bound) {
    if (above ? value > bound : value < bound) return value;
    std::ostringstream message;
    message << "score." << key << " is " << value << ", but must be " << (above ? "above " : "below ")
            << bound;
    r.error(*t.get(key), message.str());
  };
  if (auto* n = t.get("widely"))
    rule.widely = open_bound("widely", r.number_in(*n, "score.widely", 0.0, 1.0), true, 0.0);
  if (auto* n = t.get("far"))
    rule.far = open_bound("far", r.number_in(*n, "score.far", 0.0, 10.0), true, 0.0);
  if (auto* n = t.get("most"))
    rule.most = open_bound("most", r.number_in(*n, "score.most", 0.0, 1.0), false, 1.0);
  return rule;
}

// One [[scenes]] table; `task` holds the light setups it may name, `names` the scenes' names
// so far (its own is added).
Scene read_scene(const Reader& r, const toml::node& node, const fs::path& base_dir, const Task& task,
                 std::set<std::string>& names) {
  const toml::table& t = r.table(node, "a scene");
  r.only_keys(t, "a scene",
              {"name", "mesh", "model", "camera", "material", "lights", "description", "hard", "resolution"});
  Scene scene;
  scene.where = r.where(node);
  scene.name = r.string(*required(r, t, "name", "a scene"), "scene name");
  if (!names.insert(scene.name).second)
    r.error(*t.get("name"), "a second scene is named '" + scene.name + "'");
  scene.mesh = read_mesh(r, *required(r, t, "mesh", "scene '" + scene.name + "'"), base_dir);
  if (auto* n = t.get("model")) scene.model = read_transform(r, *n);
  if (auto* n = t.get("camera")) scene.camera = read_camera(r, *n);
  if (auto* n = t.get("material")) scene.material = read_material(r, *n);
  if (auto* n = t.get("description"))
    scene.description = r.string(*n, "scene '" + scene.name + "'.description");
  if (auto* n = t.get("hard")) scene.hard = r.boolean(*n, "scene '" + scene.name + "'.hard");
  if (auto* n = t.get("resolution"))
    scene.resolution = r.integer_in(*n, "scene '" + scene.name + "'.resolution", 16, 2048);
  const toml::node& light_names = *required(r, t, "lights", "scene '" + scene.name + "'");
  scene.lights = r.strings(light_names, "scene lights");
  if (scene.lights.empty()) r.error(light_names, "a scene needs at least one light setup");
  for (const std::string& light_name : scene.lights)
    if (task.light(light_name) == nullptr)
      r.error(light_names, "scene '" + scene.name + "' names the light '" + light_name +
                               "', which [lights] does not define");
  return scene;
}

// [[scenes]]: at least one, each named once. The node, for problems that concern them all.
const toml::node& read_scenes(const Reader& r, const toml::table& root, const fs::path& base_dir,
                              Task& task) {
  const toml::node& scenes_node = *required(r, root, "scenes", "the task file");
  const toml::array* scenes = scenes_node.as_array();
  if (scenes == nullptr || scenes->empty())
    r.error(scenes_node, "scenes must be a list of [[scenes]] tables, at least one");
  std::set<std::string> scene_names;
  for (const toml::node& node : *scenes)
    task.scenes.push_back(read_scene(r, node, base_dir, task, scene_names));
  return scenes_node;
}

// The task must be gradable at its own resolution within the default memory limit: a problem at
// [resolution] (or at the scenes when the task file gives none), or at the largest scene when the
// scenes drawn at their own resolution are why.
void check_memory_fits(const Reader& r, const toml::table& root, const toml::node& scenes_node,
                       const Task& task) {
  const Result<void> fits = check_memory(task, task.resolution, kDefaultMemoryBytes);
  if (fits) return;
  const std::string& problem = fits.error().message;
  // A scene of its own size keeps it whatever the task's resolution: the advice is about those
  // scenes, at the largest one's line, with the size each may have.
  if (std::optional<OwnSizeCap> own = own_size_cap(task, kDefaultMemoryBytes); own && !own->scenes.empty()) {
    const Scene& first = task.scenes[own->scenes.front()];
    std::string names;
    for (std::size_t i = 0; i < own->scenes.size() && i < 6; ++i)
      names += (i ? ", '" : "'") + task.scenes[own->scenes[i]].name + "'";
    if (own->scenes.size() > 6) names += " and " + std::to_string(own->scenes.size() - 6) + " more";
    const std::string cap = std::to_string(own->cap);
    throw SpecError{{first.where, std::string(own->scenes.size() == 1 ? "scene " : "scenes ") + names +
                                      (own->scenes.size() == 1 ? " is" : " are") +
                                      " drawn at their own resolution (up to " +
                                      std::to_string(first.resolution) + " px), and " +
                                      problem.substr(0, problem.find(':')) + ": give " +
                                      (own->scenes.size() == 1 ? "it" : "each") + " at most " + cap + " px"}};
  }
  r.error(root.get("resolution") ? *root.get("resolution") : scenes_node, problem);
}

// The task file, table by table in the order a task file gives them; then the checks that
// concern several tables at once.
Task read_task(const Reader& r, const toml::table& root) {
  const fs::path base_dir = fs::path(r.path()).parent_path();
  Task task;
  task.spec_path = r.path();
  task.folder = base_dir.string();
  r.only_keys(root, "the task file",
              {"name", "title", "max_score", "resolution", "files", "reference", "interface", "model",
               "terms", "tolerance", "score", "lights", "scenes"});
  task.name = r.string(*required(r, root, "name", "the task file"), "name");
  if (auto* n = root.get("title")) task.title = r.string(*n, "title");
  if (auto* n = root.get("max_score")) task.max_score = r.number_in(*n, "max_score", 0.0, 1e6);
  if (auto* n = root.get("resolution")) task.resolution = r.integer_in(*n, "resolution", 16, 2048);

  read_files(r, root, task);
  read_reference(r, root, base_dir, task);

  const toml::node& interface_node = *required(r, root, "interface", "the task file");
  task.interface = read_interface(r, interface_node);
  task.model = read_model(r, *required(r, root, "model", "the task file"));

  if (auto* n = root.get("tolerance")) {
    const toml::table& t = r.table(*n, "[tolerance]");
    r.only_keys(t, "[tolerance]",
                {"absolute", "edge_radius", "max_fail_fraction", "sensitivity_degrees", "sensitivity"});
    task.tolerance = read_tolerance(r, t, task.tolerance, "tolerance");
  }
  read_terms(r, root, task);
  if (auto* n = root.get("score")) task.score = read_score(r, *n);

  const toml::table& lights = r.table(*required(r, root, "lights", "the task file"), "[lights]");
  for (const auto& [key, value] : lights)
    task.lights.push_back(
        read_light_setup(r, std::string(key.str()), value, light_colours(task.interface)));
  if (task.lights.empty()) r.error(lights, "[lights] must define at least one light setup");

  const toml::node& scenes_node = read_scenes(r, root, base_dir, task);
  check_needed_roles(r, *interface_node.as_table()->get("uniforms"), task);
  check_memory_fits(r, root, scenes_node, task);
  return task;
}

// A mistake's [parameter]: a macro, and the numbers or the words it may stand for.
MistakeParameter read_parameter(const Reader& r, const toml::node& node) {
  const toml::table& t = r.table(node, "[parameter]");
  r.only_keys(t, "[parameter]", {"name", "values", "range", "labels"});
  MistakeParameter parameter;
  parameter.where = r.where(t);
  const toml::node& name = *required(r, t, "name", "[parameter]");
  parameter.name = r.string(name, "parameter.name");
  const bool macro = parameter.name.size() <= 64 && !std::isdigit(static_cast<unsigned char>(parameter.name[0])) &&
                     std::all_of(parameter.name.begin(), parameter.name.end(), [](char c) {
                       return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
                     });
  if (!macro || parameter.name.starts_with("GL_"))
    r.error(name, "parameter.name must be a macro name of capitals, digits and '_' (like ANGLE_UNIT), not starting "
                  "with GL_ or a digit");
  const toml::node& values = *required(r, t, "values", "[parameter]");
  const toml::array* list = values.as_array();
  if (list == nullptr || list->empty())
    r.error(values, "parameter.values must be a list of numbers or of strings, at least one");
  parameter.numeric = (*list)[0].is_number();
  double low = std::numeric_limits<double>::max(), high = std::numeric_limits<double>::lowest();
  for (const toml::node& item : *list) {
    if (item.is_number() != parameter.numeric)
      r.error(item, "parameter.values must be all numbers or all strings");
    if (parameter.numeric) {
      const double value = r.number_in(item, "parameter.values", -1e6, 1e6);
      low = std::min(low, value);
      high = std::max(high, value);
      parameter.values.push_back(glsl_float(value));
      continue;
    }
    // What GLSL reads in place of the macro: a name or a short expression, never a line of its own.
    const std::string word = r.string(item, "parameter.values");
    const bool safe = word.size() <= 80 && std::all_of(word.begin(), word.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_ .+-*/(),").find(c) != std::string_view::npos;
    });
    if (!safe)
      r.error(item, "parameter.values: '" + word.substr(0, 80) +
                        "' must be a GLSL name or short expression (letters, digits, _ . + - * / ( ) and ,)");
    parameter.values.push_back(word);
  }
  if (auto* n = t.get("range")) {
    if (!parameter.numeric) r.error(*n, "parameter.range is for numbers; words are tried one by one");
    const toml::array* range = n->as_array();
    if (range == nullptr || range->size() != 2) r.error(*n, "parameter.range must be two numbers, [low, high]");
    parameter.low = r.number_in((*range)[0], "parameter.range", -1e6, 1e6);
    parameter.high = r.number_in((*range)[1], "parameter.range", -1e6, 1e6);
    if (parameter.high <= parameter.low) r.error(*n, "parameter.range must go from low to a higher high");
    if (low < parameter.low || high > parameter.high)
      r.error(*n, "parameter.range must hold every one of parameter.values");
  } else if (parameter.numeric) {
    parameter.low = low;
    parameter.high = high;
  }
  if (auto* n = t.get("labels")) {
    if (parameter.numeric) r.error(*n, "parameter.labels are for words; a number is shown as it is");
    parameter.labels = r.strings(*n, "parameter.labels");
    if (parameter.labels.size() != parameter.values.size())
      r.error(*n, "parameter.labels needs one label for each of parameter.values");
  }
  return parameter;
}

Mistake read_mistake(const Reader& r, const toml::table& root, const Task& task, const fs::path& folder) {
  Mistake mistake;
  mistake.name = folder.filename().string();
  mistake.folder = folder.string();
  mistake.where = r.where(root);
  r.only_keys(root, "mistake.toml", {"code", "terms", "message", "hint", "parameter"});
  const toml::node& code = *required(r, root, "code", "mistake.toml");
  mistake.code = r.string(code, "code");
  const bool code_ok = mistake.code.find('.') != std::string::npos &&
                       std::all_of(mistake.code.begin(), mistake.code.end(), [](char c) {
                         return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.';
                       });
  if (!code_ok)
    r.error(code, "code must look like \"diffuse.not_clamped\": lowercase letters, digits, '_' and '.'");
  const toml::node& terms = *required(r, root, "terms", "mistake.toml");
  for (const std::string& name : r.strings(terms, "terms")) {
    std::optional<Term> term = parse_term(name);
    if (!term) r.error(terms, "unknown term '" + name + "'");
    if (task.judged(*term) == nullptr) r.error(terms, "the task does not judge the term '" + name + "'");
    mistake.terms.push_back(*term);
  }
  if (mistake.terms.empty()) r.error(terms, "a mistake makes at least one term wrong");
  mistake.message = r.string(*required(r, root, "message", "mistake.toml"), "message");
  mistake.hint = r.string(*required(r, root, "hint", "mistake.toml"), "hint");
  if (auto* n = root.get("parameter")) mistake.parameter = read_parameter(r, *n);
  return mistake;
}

// The mistake library: every mistakes/<name>/mistake.toml beside the task file.
Result<std::vector<Mistake>> load_mistakes(const Task& task) {
  std::vector<Mistake> out;
  const fs::path root = fs::path(task.folder) / "mistakes";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(root, ec))
    if (std::error_code entry_ec; entry.is_directory(entry_ec)) folders.push_back(entry.path());
  std::sort(folders.begin(), folders.end());
  std::set<std::string> codes;
  for (const fs::path& folder : folders) {
    const std::string path = (folder / "mistake.toml").string();
    if (std::error_code link_ec; fs::symlink_status(path, link_ec).type() == fs::file_type::not_found)
      return fail({path, 0, 0}, "every folder under mistakes/ needs a mistake.toml");
    Result<std::string> text = read_toml_file(path, "mistake file");
    if (!text) return std::unexpected(text.error());
    Reader reader(path);
    try {
      toml::table table = toml::parse(*text, path);
      Mistake mistake = read_mistake(reader, table, task, folder);
      for (const std::string* file : {&task.vertex_file, &task.fragment_file}) {
        std::error_code file_ec;
        if (!fs::is_regular_file(folder / *file, file_ec))
          reader.error(table, "the mistake's folder has no " + *file +
                                  ": a mistake is a whole copy of the reference with one thing changed");
      }
      if (!codes.insert(mistake.code).second)
        reader.error(*table.get("code"), "a second mistake has the code '" + mistake.code + "'");
      out.push_back(std::move(mistake));
    } catch (const toml::parse_error& error) {
      const toml::source_region& region = error.source();
      return fail({path, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)},
                  "this is not valid TOML: " + std::string(error.description()));
    } catch (const SpecError& error) {
      return std::unexpected(error.problem);
    }
  }
  return out;
}

}  // namespace

// A problem at its line when `text` holds TOML nested deeper than the TOML reader can follow
// (a dotted key of thousands of parts overflows its stack); nothing when it is readable.
static std::optional<Problem> toml_too_deep(const std::string& text, const std::string& path) {
  // toml++ limits the nesting of arrays and inline tables, but follows a dotted key
  // (a.b.c.d...) by recursion, one level a part: a key of some 35,000 parts overflows the stack.
  // No task needs more than a few parts; 64 dots outside strings and comments in one line is
  // refused at that line.
  constexpr int kMaxDots = 64;
  int line = 1, dots = 0;
  char quote = 0;
  bool comment = false;
  for (const char c : text) {
    if (c == '\n') {
      ++line;
      dots = 0;
      comment = false;
      quote = 0;  // a string ends with its line (a multi-line one is only counted more loosely)
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '#') comment = true;
    if (c == '"' || c == '\'') quote = c;
    if (c == '.' && ++dots > kMaxDots) {
      Problem problem;  // member by member: a braced temporary makes GCC 12 at -O3 warn falsely
      problem.where.file = path;
      problem.where.line = line;
      problem.message = "this line has a key of more than " + std::to_string(kMaxDots) +
                        " dotted parts, deeper than any task needs";
      return problem;
    }
  }
  return std::nullopt;
}

Result<std::string> read_toml_file(const std::string& path, const std::string& what) {
  Result<std::string> text = read_input_file(path, kMaxSpecBytes, what);
  if (!text) return text;
  if (std::optional<Problem> deep = toml_too_deep(*text, path)) return std::unexpected(*deep);
  return text;
}

Result<Task> parse_task(const std::string& text, const std::string& spec_path) {
  if (std::optional<Problem> deep = toml_too_deep(text, spec_path)) return std::unexpected(*deep);
  Reader reader(spec_path);
  try {
    toml::table root = toml::parse(text, spec_path);
    return read_task(reader, root);
  } catch (const toml::parse_error& error) {
    const toml::source_region& region = error.source();
    return fail({spec_path, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)},
                "this is not valid TOML: " + std::string(error.description()));
  } catch (const SpecError& error) {
    return std::unexpected(error.problem);
  }
}

Result<Task> load_task(const std::string& spec_path) {
  Result<std::string> text = read_input_file(spec_path, kMaxSpecBytes, "task file");
  if (!text) return std::unexpected(text.error());
  Result<Task> task = parse_task(*text, spec_path);
  if (!task) return task;
  // The files the task names, each blamed on the line that names it.
  for (const std::string* file : {&task->vertex_file, &task->fragment_file}) {
    const std::string path = (fs::path(task->reference_dir) / *file).string();
    if (std::string kind = not_a_regular_file(path); kind == "does not exist")
      return fail(task->reference_where, "the reference folder '" + task->reference_dir + "' has no " +
                                             *file + " (the shader file that [files] names)");
    else if (!kind.empty())
      return fail(task->reference_where, "the reference's " + *file + " (" + path + ") " + kind);
  }
  for (const Scene& scene : task->scenes) {
    std::error_code ec;
    if (scene.mesh.shape != "obj") continue;
    if (std::string kind = not_a_regular_file(scene.mesh.file); !kind.empty())
      return fail(scene.mesh.where,
                  "the mesh file '" + scene.mesh.file + "' of scene '" + scene.name + "' " + kind);
  }
  Result<std::vector<Mistake>> mistakes = load_mistakes(*task);
  if (!mistakes) return std::unexpected(mistakes.error());
  task->mistakes = std::move(*mistakes);
  return task;
}

}  // namespace grader::spec
