// The task file `grader init` writes: [files], [interface] from the guesses with a comment at each,
// [model] as the oracle chose it, and the standard battery. The battery's values keep every
// channel below 1 where the terms add up (no saturation hides a mistake), give grey values where
// a strength is a float, and light each slot with the kinds its roles can carry.
#include "init/draft.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>
#include <sstream>

namespace grader::init {

using spec::Role;
using spec::Term;

namespace {

bool has_term(const Draft& d, Term t) { return std::find(d.terms.begin(), d.terms.end(), t) != d.terms.end(); }
bool constant(const Draft& d, Role r) {
  return std::find(d.constants.begin(), d.constants.end(), r) != d.constants.end();
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  std::string s = text;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string vec(const glm::vec3& v) { return "[" + number(v.x) + ", " + number(v.y) + ", " + number(v.z) + "]"; }

// How the lights give their intensities.
enum class Colours { per_term, one_colour, ambient_and_intensity };

Colours colours_of(const Guesses& g, const Draft& d) {
  if (g.has(Role::light_colour) || constant(d, Role::light_colour)) return Colours::one_colour;
  if (g.has(Role::light_intensity)) return Colours::ambient_and_intensity;
  return Colours::per_term;
}

// Whether a role's uniform is a float (a scalar strength), so its values must be grey.
bool scalar(const Guesses& g, Role role) {
  const UniformGuess* u = g.find(role);
  return u != nullptr && u->type == "float";
}

glm::vec3 grey_if(const Guesses& g, Role role, const glm::vec3& v) {
  return scalar(g, role) ? glm::vec3(v.y) : v;
}

// One light of the battery, before it is written for a slot.
struct BatteryLight {
  spec::LightKind kind = spec::LightKind::directional;
  glm::vec3 direction{0.0f}, position{0.0f};
  std::string description;
  int look = 0;  // 0: white-ish; 1: a different colour per term; 2: white-ish, a brighter ambient
  float cutoff = 25.0f, exponent = 4.0f;
};

std::string light_table(const Guesses& g, const Draft& d, const BatteryLight& l, int slot, int lights) {
  std::ostringstream out;
  const char* kinds[] = {"directional", "point", "spot", "headlight"};
  out << "type = \"" << kinds[static_cast<int>(l.kind)] << "\"\n";
  if (!l.description.empty()) out << "description = " << quoted(l.description) << "\n";
  if (l.kind == spec::LightKind::directional || l.kind == spec::LightKind::spot)
    out << "direction = " << vec(l.direction) << "\n";
  if (l.kind == spec::LightKind::point || l.kind == spec::LightKind::spot)
    out << "position = " << vec(l.position) << "\n";
  if (l.kind == spec::LightKind::spot) out << "cutoff = " << number(l.cutoff) << "\nexponent = " << number(l.exponent) << "\n";
  const bool attenuated = slot < static_cast<int>(g.slots.size()) && g.slots[static_cast<std::size_t>(slot)].attenuated;
  if (d.model.attenuation && attenuated && (l.kind == spec::LightKind::point || l.kind == spec::LightKind::spot))
    out << "attenuation = [1.0, 0.09, 0.032]\n";
  // Two lights share the brightness of one.
  const float share = lights > 1 ? 0.55f : 1.0f;
  // From behind, the ambient term is most of what shows: a brighter one there, so that an
  // ambient term a tenth too dark is beyond the tolerance.
  const glm::vec3 ambient = l.look == 2   ? glm::vec3(0.5f, 0.5f, 0.55f)
                            : l.look == 0 ? glm::vec3(0.25f, 0.25f, 0.3f)
                                          : glm::vec3(0.1f, 0.35f, 0.15f);
  const glm::vec3 diffuse = l.look != 1 ? glm::vec3(0.9f, 0.85f, 0.8f) : glm::vec3(0.3f, 0.5f, 1.0f);
  const glm::vec3 specular = l.look != 1 ? glm::vec3(1.0f, 1.0f, 1.0f) : glm::vec3(1.0f, 0.6f, 0.2f);
  switch (colours_of(g, d)) {
    case Colours::one_colour: {
      const glm::vec3 colour = constant(d, Role::light_colour)
                                   ? glm::vec3(1.0f)
                                   : (l.look != 1 ? glm::vec3(1.0f, 0.95f, 0.9f) : glm::vec3(0.5f, 0.8f, 1.0f));
      out << "colour = " << vec(grey_if(g, Role::light_colour, colour * share)) << "\n";
      break;
    }
    case Colours::ambient_and_intensity:
      out << "ambient = " << vec(grey_if(g, Role::light_ambient, ambient * share)) << "\n";
      out << "intensity = " << vec(grey_if(g, Role::light_intensity, diffuse * share)) << "\n";
      break;
    case Colours::per_term:
      if (has_term(d, Term::ambient)) out << "ambient = " << vec(grey_if(g, Role::light_ambient, ambient * share)) << "\n";
      if (has_term(d, Term::diffuse)) out << "diffuse = " << vec(grey_if(g, Role::light_diffuse, diffuse * share)) << "\n";
      if (has_term(d, Term::specular))
        out << "specular = " << vec(grey_if(g, Role::light_specular, specular * share)) << "\n";
      break;
  }
  return out.str();
}

// The kind a slot's light takes in an ordinary setup, and whether it can be a point light too.
spec::LightKind slot_kind(const Guesses& g, const Draft& d, int slot) {
  if (d.headlight_light) return spec::LightKind::headlight;
  if (slot >= static_cast<int>(g.slots.size())) return spec::LightKind::directional;
  const SlotKinds& k = g.slots[static_cast<std::size_t>(slot)];
  if (k.spot && k.positioned) return spec::LightKind::spot;
  if (k.positioned && !k.homogeneous) return spec::LightKind::point;
  if (k.positioned && k.homogeneous && !k.directed) return spec::LightKind::point;
  return spec::LightKind::directional;
}

// The battery's light for `kind` in the named role of the battery ("key", "back", ...).
BatteryLight battery_light(spec::LightKind kind, const std::string& which) {
  using K = spec::LightKind;
  BatteryLight l;
  l.kind = kind;
  struct Place {
    const char* name;
    glm::vec3 direction, position;
    const char* words;
    int look;
  };
  static const Place places[] = {
      {"key", {-1.0f, -0.8f, -1.0f}, {2.0f, 1.8f, 2.5f}, "from the upper right, in front of the object", 0},
      {"back", {-0.4f, -0.3f, 1.0f}, {0.8f, 0.6f, -2.5f}, "from behind the object, toward the camera", 0},
      {"behind", {0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, -3.0f}, "from exactly behind the object, toward the camera", 2},
      {"coloured", {0.9f, -0.4f, -0.7f}, {-2.2f, 1.0f, 1.8f}, "from the left, in a different colour for each term", 1},
      {"near", {-1.0f, -0.8f, -1.0f}, {0.7f, 0.6f, 1.3f}, "close to the object, in front of it", 0},
      {"grazing", {-0.999550f, 0.0f, -0.029987f}, {4.0f, 0.0f, 0.12f}, "almost parallel to the surface, at grazing incidence", 0},
      {"above", {0.0f, -1.0f, -0.35f}, {0.0f, 1.2f, 0.3f}, "from above, a little in front", 0},
  };
  for (const Place& p : places)
    if (which == p.name) {
      l.direction = p.direction;
      l.position = p.position;
      l.description = p.words;
      l.look = p.look;
    }
  if (kind == K::spot) {
    // Aimed at the object's centre, its cone narrower than the sphere: the edge shows.
    l.direction = -l.position;
    l.cutoff = which == "near" ? 35.0f : 15.0f;
    l.exponent = which == "coloured" ? 0.0f : 6.0f;
    l.description = std::string("a spot light ") + l.description + ", aimed at the object";
  }
  if (kind == K::headlight) l.description = "a light at the camera";
  return l;
}

struct SceneText {
  std::string name, description, mesh, model, camera;
  std::vector<std::string> lights;
  bool hard = false;
  int resolution = 0;
  float shininess = 20.0f;
  int palette = 0;  // which material colours
};

std::string material_text(const Guesses& g, const Draft& d, const SceneText& s) {
  static const glm::vec3 ka[] = {{0.25f, 0.15f, 0.1f}, {0.3f, 0.3f, 0.4f}, {0.15f, 0.2f, 0.15f}};
  static const glm::vec3 kd[] = {{0.2f, 0.5f, 0.65f}, {0.6f, 0.35f, 0.2f}, {0.45f, 0.55f, 0.3f}};
  static const glm::vec3 ks[] = {{0.5f, 0.5f, 0.4f}, {0.35f, 0.45f, 0.5f}, {0.4f, 0.4f, 0.4f}};
  static const glm::vec3 ke[] = {{0.1f, 0.05f, 0.15f}, {0.05f, 0.1f, 0.05f}, {0.1f, 0.1f, 0.0f}};
  static const glm::vec3 colour[] = {{0.6f, 0.35f, 0.2f}, {0.35f, 0.5f, 0.6f}, {0.45f, 0.55f, 0.5f}};
  const int p = s.palette % 3;
  const bool coloured = g.has(Role::object_colour);
  std::vector<std::string> parts;
  // With an object colour, the strengths are small numbers beside it (the lecture's scalars).
  if (coloured) parts.push_back("colour = " + vec(colour[p]));
  auto add = [&](const char* key, Role role, glm::vec3 value) {
    // Strengths beside the object's colour: ambient, specular and emission (diffuse 1).
    static const float strength_a[] = {0.15f, 0.3f, 0.2f}, strength_s[] = {0.5f, 0.35f, 0.3f};
    if (coloured) value = glm::vec3(key[1] == 'a' ? strength_a[p] : key[1] == 'd' ? 1.0f : strength_s[p]);
    if (constant(d, role)) value = glm::vec3(1.0f);
    parts.push_back(std::string(key) + " = " + vec(grey_if(g, role, value)));
  };
  if (has_term(d, Term::ambient)) add("ka", Role::ka, ka[p]);
  if (has_term(d, Term::diffuse) || d.model.headlight) add("kd", Role::kd, kd[p]);
  if (has_term(d, Term::specular)) {
    add("ks", Role::ks, ks[p]);
    parts.push_back("shininess = " + number(s.shininess));
  }
  if (has_term(d, Term::emission)) add("ke", Role::ke, ke[p]);
  std::string out = "{ ";
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? ", " : "") + parts[i];
  return out + " }";
}

// The light setups of the battery, by their names, for the task's slots.
std::vector<std::pair<std::string, std::vector<BatteryLight>>> battery_lights(const Guesses& g, const Draft& d) {
  const int slots = d.headlight_light ? 1 : std::max(1, std::min(g.light_slots, kMaxGuessedSlots));
  std::vector<std::pair<std::string, std::vector<BatteryLight>>> out;
  if (d.headlight_light) {
    out.push_back({"headlight", {battery_light(spec::LightKind::headlight, "key")}});
    return out;
  }
  // Every setup fills every slot: the first slot takes the named place, the others its fill.
  auto setup = [&](const std::string& name, const char* place, const char* fill,
                   std::optional<spec::LightKind> first_kind = std::nullopt) {
    std::vector<BatteryLight> lights;
    for (int s = 0; s < slots; ++s) {
      const spec::LightKind kind = s == 0 && first_kind ? *first_kind : slot_kind(g, d, s);
      lights.push_back(battery_light(kind, s == 0 ? place : fill));
    }
    out.push_back({name, lights});
  };
  setup("key", "key", "coloured");
  setup("back", "back", "above");
  setup("behind", "behind", "key");
  setup("coloured", "coloured", "back");
  const spec::LightKind first = slot_kind(g, d, 0);
  if (first == spec::LightKind::point || first == spec::LightKind::spot) setup("near", "near", "back");
  // A vec4 position carries both kinds: the same uniform lights a directional setup too.
  if (!g.slots.empty() && g.slots[0].homogeneous && first == spec::LightKind::point)
    setup("sun", "key", "coloured", spec::LightKind::directional);
  if (first == spec::LightKind::directional) setup("grazing", "grazing", "behind");
  setup("above", "above", "key");
  return out;
}

std::vector<SceneText> battery_scenes(const Guesses& g, const Draft& d) {
  std::vector<SceneText> scenes;
  const bool specular = has_term(d, Term::specular);
  const bool directional = !d.headlight_light && slot_kind(g, d, 0) == spec::LightKind::directional;
  const bool normal_matrix = g.has(Role::normal_matrix);
  const char* sphere = "{ shape = \"sphere\", slices = 48, stacks = 24 }";
  auto lights = [&](std::vector<std::string> names) {
    if (d.headlight_light) return std::vector<std::string>{"headlight"};
    return names;
  };
  scenes.push_back({"sphere", "a rotated sphere", sphere, "{ rotate = [20.0, 35.0, 0.0] }", "",
                    lights({"key", "back", "behind", "sun"}), false, 0, 20.0f, 0});
  if (normal_matrix)
    scenes.push_back({"ellipsoid", "a sphere stretched unevenly, by a non-uniform scale", sphere,
                      "{ scale = [1.6, 0.6, 1.0], rotate = [0.0, 0.0, 30.0] }", "{ eye = [0.8, 1.2, 3.8] }",
                      lights({"key", "coloured"}), false, 0, 48.0f, 1});
  else
    scenes.push_back({"large-sphere", "a larger sphere, seen from above", sphere,
                      "{ scale = [1.3, 1.3, 1.3], rotate = [0.0, 0.0, 30.0] }", "{ eye = [0.8, 1.2, 3.8] }",
                      lights({"key", "coloured"}), false, 0, 48.0f, 1});
  scenes.push_back({"coarse-sphere", "a coarse sphere with large facets", "{ shape = \"sphere\", slices = 8, stacks = 6 }",
                    "{ rotate = [10.0, 20.0, 0.0] }", "", lights({"key", "coloured", "above", "sun"}), false, 0, 16.0f, 2});
  scenes.push_back({"torus", "a torus seen from above", "{ shape = \"torus\", major = 0.75, minor = 0.35, rings = 48, sides = 24 }",
                    "{ rotate = [30.0, 0.0, 15.0] }", "{ eye = [0.0, 2.2, 3.2] }", lights({"coloured", "near"}),
                    false, 0, 8.0f, 1});
  // Far from its own origin: vertices around (40, -25, 30), moved back by the model matrix. A
  // normal given w = 1 picks up the translation there.
  scenes.push_back({"far-mesh", "a sphere modelled far from its own origin",
                    "{ shape = \"sphere\", slices = 48, stacks = 24, offset = [40.0, -25.0, 30.0] }",
                    "{ translate = [-40.0, 25.0, -30.0] }", "", lights({"key", "above"}), false, 0, 20.0f, 2});
  scenes.push_back({"plane", "a floor seen in perspective", "{ shape = \"plane\", divisions = 8 }",
                    "{ scale = [2.0, 2.0, 2.0], rotate = [-70.0, 0.0, 0.0] }", "{ eye = [0.0, 0.6, 3.0] }",
                    lights({"above"}), false, 0, 16.0f, 0});
  // One quad from just above, in strong perspective: what a vertex shader computes for the
  // fragments (a view or light vector interpolated) is far off inside it.
  scenes.push_back({"perspective-plane", "a large plane seen from just above, in strong perspective",
                    "{ shape = \"plane\", divisions = 1 }", "", "{ eye = [0.0, -1.8, 0.45], target = [0.0, 0.2, 0.0] }",
                    lights({"above", "key"}), false, 0, 16.0f, 1});
  // The back of an open surface, turned toward the camera.
  scenes.push_back({"plane-back", "the back of a plane, turned a little", "{ shape = \"plane\", divisions = 4 }",
                    "{ rotate = [10.0, 160.0, 0.0] }", "", lights({"key", "behind"}), false, 0, 16.0f, 2});
  // A dull, wide highlight lit from behind: a highlight not gated by n.l > 0 shows on the unlit
  // side, as a ring around the silhouette.
  if (specular)
    scenes.push_back({"dull-sphere", "a sphere with a wide, dull highlight, lit from behind", sphere,
                      "{ rotate = [15.0, -25.0, 0.0] }", "", lights({"behind", "back"}), false, 0, 3.0f, 1});
  if (specular)
    scenes.push_back({"sharp-highlight", "a sphere with a small, sharp highlight, a hard case", sphere,
                      "{ rotate = [0.0, 20.0, 0.0] }", "", lights({"key"}), true, 0, 256.0f, 0});
  if (directional)
    scenes.push_back({"grazing-plane", "a plane lit almost edge-on, a hard case", "{ shape = \"plane\", divisions = 8 }",
                      "", "", lights({"grazing"}), true, 64, 16.0f, 0});
  if (directional)
    scenes.push_back({"huge-sphere", "a sphere a hundred times larger, seen from far, a hard case", sphere,
                      "{ scale = [100.0, 100.0, 100.0], rotate = [20.0, 35.0, 0.0] }",
                      "{ eye = [0.0, 0.0, 400.0], near = 1.0, far = 1000.0 }", lights({"key"}), true, 64, 20.0f, 1});
  // Scenes whose lights the battery does not have for these slots are dropped.
  std::vector<std::string> names;
  for (const auto& [name, ls] : battery_lights(g, d)) names.push_back(name);
  for (SceneText& s : scenes)
    std::erase_if(s.lights, [&](const std::string& l) { return std::find(names.begin(), names.end(), l) == names.end(); });
  std::erase_if(scenes, [](const SceneText& s) { return s.lights.empty(); });
  return scenes;
}

const char* kind_word(spec::Space s) { return s == spec::Space::view ? "view" : "world"; }

void write_interface(std::ostringstream& out, const Guesses& g, const Draft& d) {
  out << "[interface]\n";
  out << "space = \"" << kind_word(d.space) << "\"\n";
  if (!g.output.empty()) out << "output = " << quoted(g.output) << "\n";
  if (!d.constants.empty()) {
    out << "# Held in the reference's shader, with no uniform: ";
    out << (constant(d, Role::kd) ? "the diffuse term's strength is 1" : "") << (constant(d, Role::kd) && constant(d, Role::light_colour) ? "; " : "")
        << (constant(d, Role::light_colour) ? "the light is white" : "") << ".\nconstants = [";
    for (std::size_t i = 0; i < d.constants.size(); ++i)
      out << (i ? ", " : "") << "\"" << spec::role_info(d.constants[i]).name << "\"";
    out << "]\n";
  }
  out << "\n[interface.uniforms]\n";
  // One line a role; a per-light role lists a name per slot.
  std::vector<Role> written;
  for (const UniformGuess& u : g.uniforms) {
    if (!u.role || std::find(written.begin(), written.end(), *u.role) != written.end()) continue;
    const spec::RoleInfo& info = spec::role_info(*u.role);
    written.push_back(*u.role);
    std::string value, why;
    if (!info.per_light) {
      value = quoted(u.name);
      why = u.why;
    } else {
      value = "[";
      for (int s = 0; s < g.light_slots; ++s) {
        const UniformGuess* at = g.find(*u.role, s);
        value += (s ? ", " : "") + quoted(at ? at->name : "");
      }
      value += "]";
      why = u.why;
    }
    out << info.name << " = " << value << "   # guessed: " << why << " (" << u.type << ")\n";
  }
  for (const UniformGuess& u : g.uniforms)
    if (!u.role && !u.fixed)
      out << "# could not guess: '" << u.name << "' (" << u.type << ")"
          << (u.why.empty() ? ": no role's spelling fits its name; name its role above, or set it in [interface.fixed]" : ": " + u.why)
          << "\n";
  out << "\n[interface.attributes]\n";
  for (const AttributeGuess& a : g.attributes)
    out << spec::attribute_key(a.attribute) << " = " << quoted(a.name) << "   # guessed: " << a.why << "\n";
  // The task needs a normal even where the reference reads none (an ambient term, a face
  // normal from derivatives): the position's name with "normal" in it, for students who read one.
  const bool has_normal = std::any_of(g.attributes.begin(), g.attributes.end(),
                                      [](const AttributeGuess& a) { return a.attribute == spec::Attribute::normal; });
  if (!has_normal) {
    std::string normal = "aNormal";
    for (const AttributeGuess& a : g.attributes)
      if (a.attribute == spec::Attribute::position)
        for (const char* word : {"Position", "position", "Pos", "pos", "Vertex", "vertex"})
          if (const std::size_t at = a.name.find(word); at != std::string::npos) {
            normal = a.name.substr(0, at) + (std::isupper(static_cast<unsigned char>(word[0])) ? "Normal" : "normal") +
                     a.name.substr(at + std::char_traits<char>::length(word));
            break;
          }
    out << "normal = " << quoted(normal) << "   # the reference reads no normal: the name a student's would have\n";
  }
  for (const std::string& a : g.unknown_attributes)
    out << "# could not guess: the input '" << a << "': name it position, normal, texcoord or tangent above\n";
  // What the framework feeds though the reference reads none: a student who reads it is refused
  // unless it is declared.
  const bool has_texcoord = std::any_of(g.attributes.begin(), g.attributes.end(),
                                        [](const AttributeGuess& a) { return a.attribute == spec::Attribute::texcoord; });
  if (!has_texcoord)
    out << "# texcoord = \"...\"   # the reference reads no texture coordinates: if your framework feeds them, "
           "name them here, or a student's shader that reads them is refused\n";
  bool fixed_header = false;
  for (const UniformGuess& u : g.uniforms) {
    if (!u.fixed) continue;
    if (!fixed_header) out << "\n[interface.fixed]\n";
    fixed_header = true;
    out << u.name << " = " << (u.type == "bool" ? "true" : "1") << "   # guessed: " << u.why
        << "; check the value the assignment means\n";
  }
}

}  // namespace

std::vector<TermChoice> term_choices(const Guesses& g, bool headlight_light) {
  // Each choice built on its own (GCC 14 at -O2 warns falsely of copying one whose vectors grew).
  const bool lit = headlight_light || g.has(Role::light_direction) || g.has(Role::light_position);
  auto choice = [&](bool held_diffuse) {
    TermChoice c;
    if (g.has(Role::ka)) c.terms.push_back(Term::ambient);
    if (g.has(Role::kd) || held_diffuse) c.terms.push_back(Term::diffuse);
    if (g.has(Role::ks) || g.has(Role::shininess)) c.terms.push_back(Term::specular);
    if (g.has(Role::ke)) c.terms.push_back(Term::emission);
    if (held_diffuse) c.constants.push_back(Role::kd);
    if (headlight_light && !g.has(Role::light_colour)) c.constants.push_back(Role::light_colour);
    return c;
  };
  std::vector<TermChoice> out;
  // Where a light is placed and no diffuse coefficient declared, the lecture's diffuse term held
  // at 1 in the shader is the likelier.
  if (!g.has(Role::kd) && lit) out.push_back(choice(true));
  out.push_back(choice(false));
  std::erase_if(out, [](const TermChoice& c) { return c.terms.empty(); });
  return out;
}

std::string task_text(const Guesses& g, const Draft& d) {
  std::ostringstream out;
  out << "# Written by `grader init` from the reference's shaders: every role below is a guess from\n"
         "# a name, its type and its place, said beside it; the model is the one the CPU oracle found\n"
         "# to agree with the reference's renders. Check both, then run `grader verify` on this folder.\n";
  out << "name = " << quoted(d.name) << "\n";
  out << "title = " << quoted(d.name + ": the reference's lighting, as grader init read it") << "\n";
  out << "max_score = 10\nresolution = 128\n\n";
  out << "[files]\nvertex = " << quoted(d.vertex_file) << "\nfragment = " << quoted(d.fragment_file) << "\n";
  if (d.glsl.number != 330 || d.glsl.es) out << "glsl = " << quoted(spec::glsl_spelling(d.glsl)) << "\n";
  out << "\n[reference]\nfolder = \"reference\"\n\n";
  write_interface(out, g, d);

  out << "\n[model]\n";
  if (!d.model_note.empty()) out << "# " << d.model_note << "\n";
  out << "lighting = \"" << (d.model.headlight ? "headlight" : "phong") << "\"\n";
  if (!d.model.headlight) {
    if (has_term(d, Term::specular)) {
      out << "highlight = \"" << (d.model.highlight == spec::Highlight::blinn ? "blinn" : "phong") << "\"\n";
      out << "highlight_gated = " << (d.model.highlight_gated ? "true" : "false") << "\n";
    }
    const char* shading[] = {"fragment", "vertex", "face"};
    out << "shading = \"" << shading[static_cast<int>(d.model.shading)] << "\"\n";
    if (d.model.attenuation) out << "attenuation = true\n";
    if (d.model.ambient_attenuated) out << "ambient_attenuated = true\n";
    if (!d.model.ambient_per_light && has_term(d, Term::ambient)) out << "ambient = \"material\"\n";
  }
  out << "\n[tolerance]\nabsolute = 0.0118\nedge_radius = 1\nmax_fail_fraction = 0.01\n\n";
  // The shipped tasks' shares: ambient 2, diffuse 4, specular 4 (emission 2 of them).
  out << "[terms.geometry]\nweight = 0\n";
  const std::map<Term, int> weights = {{Term::ambient, 2}, {Term::diffuse, 4}, {Term::specular, 4}, {Term::emission, 2}};
  const std::vector<Term>& terms = d.model.headlight ? std::vector<Term>{Term::diffuse} : d.terms;
  double sum = 0;
  for (Term t : terms) sum += weights.at(t);
  for (Term t : terms) out << "[terms." << spec::term_name(t) << "]\nweight = " << number(weights.at(t) * 10.0 / sum) << "\n";

  out << "\n# The standard battery: ordinary setups where each term's mistakes show, then hard cases.\n";
  const auto lights = battery_lights(g, d);
  for (const auto& [name, ls] : lights) {
    if (ls.size() == 1) {
      out << "\n[lights." << name << "]\n" << light_table(g, d, ls[0], 0, 1);
    } else {
      for (std::size_t i = 0; i < ls.size(); ++i)
        out << "\n[[lights." << name << "]]\n" << light_table(g, d, ls[i], static_cast<int>(i), static_cast<int>(ls.size()));
    }
  }
  for (const SceneText& s : battery_scenes(g, d)) {
    out << "\n[[scenes]]\nname = " << quoted(s.name) << "\ndescription = " << quoted(s.description) << "\n";
    if (s.hard) out << "hard = true\n";
    if (s.resolution) out << "resolution = " << s.resolution << "\n";
    out << "mesh = " << s.mesh << "\n";
    if (!s.model.empty()) out << "model = " << s.model << "\n";
    if (!s.camera.empty()) out << "camera = " << s.camera << "\n";
    out << "material = " << material_text(g, d, s) << "\n";
    out << "lights = [";
    for (std::size_t i = 0; i < s.lights.size(); ++i) out << (i ? ", " : "") << quoted(s.lights[i]);
    out << "]\n";
  }
  return out.str();
}

}  // namespace grader::init
