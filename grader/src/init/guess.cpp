// Roles guessed from names: each reflected uniform split into its owner (a struct or an array of
// them), its index and its member, the words of each matched against the spellings of the
// shipped tasks, learnopengl.com, the OpenGL Shading Language Cookbook, WebGL tutorials and
// homework frameworks (docs/init.md, section 2). One rule a role, in the order they are tried.
#include "init/guess.h"

#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <map>

namespace grader::init {

using spec::Role;

std::vector<std::string> words(const std::string& name) {
  std::vector<std::string> out;
  std::string word;
  auto flush = [&] {
    if (!word.empty()) out.push_back(word);
    word.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    // A new word at a capital after a small letter or a digit ("lightDir"), or at the last
    // capital of a run followed by a small letter ("MVPMatrix" -> mvp, matrix).
    if (std::isupper(c) && !word.empty()) {
      const unsigned char before = static_cast<unsigned char>(name[i - 1]);
      const bool next_small = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      if (std::islower(before) || std::isdigit(before) || (std::isupper(before) && next_small)) flush();
    }
    word += static_cast<char>(std::tolower(c));
  }
  flush();
  // A leading u, g, m or a single-letter prefix of a uniform ("uKd", "u_world", "m_kd").
  if (out.size() > 1 && (out.front() == "u" || out.front() == "g" || out.front() == "m")) out.erase(out.begin());
  return out;
}

const UniformGuess* Guesses::find(Role role, int light) const {
  for (const UniformGuess& u : uniforms)
    if (u.role == role && u.light == light) return &u;
  return nullptr;
}

bool Guesses::has(Role role) const {
  return std::any_of(uniforms.begin(), uniforms.end(), [&](const UniformGuess& u) { return u.role == role; });
}

namespace {

// One uniform's name taken apart: "lights[1].diffuse" -> owner lights, index 1, member diffuse.
struct Parts {
  std::string owner;  // a struct's or an array's name; empty for a plain uniform
  int index = -1;     // an array element's index
  std::string member;
  std::vector<std::string> owner_words, member_words;
  std::string joined;  // the member's words run together ("lightposn", "viewprojection")
};

Parts parts_of(const std::string& name) {
  Parts p;
  const std::size_t dot = name.rfind('.');
  std::string head = dot == std::string::npos ? "" : name.substr(0, dot);
  p.member = dot == std::string::npos ? name : name.substr(dot + 1);
  auto take_index = [&](std::string& text) {
    const std::size_t open = text.rfind('[');
    if (open == std::string::npos || text.back() != ']') return;
    p.index = std::atoi(text.substr(open + 1).c_str());
    text.resize(open);
  };
  if (!head.empty()) take_index(head);
  else take_index(p.member);
  p.owner = head;
  p.owner_words = words(head);
  p.member_words = words(p.member);
  for (const std::string& w : p.member_words) p.joined += w;
  return p;
}

bool any_word(const std::vector<std::string>& ws, std::initializer_list<const char*> options) {
  for (const std::string& w : ws)
    for (const char* o : options)
      if (w == o) return true;
  return false;
}

bool contains(const std::string& text, std::initializer_list<const char*> options) {
  for (const char* o : options)
    if (text.find(o) != std::string::npos) return true;
  return false;
}

bool lightish(const std::vector<std::string>& ws) {
  for (const std::string& w : ws)
    if (w.starts_with("light") || w.starts_with("lamp") || w == "sun" || w == "spot") return true;
  return false;
}

struct Rule {
  Role role;
  const char* why;
};

// A matrix, by the spaces its name joins.
std::optional<Rule> matrix_role(const std::string& type, const Parts& p) {
  const std::string& j = p.joined;
  const auto& w = p.member_words;
  const bool model = contains(j, {"model", "world", "object"}) || any_word(w, {"m"});
  const bool view = contains(j, {"view", "camera", "eye"}) || any_word(w, {"v"});
  const bool projection = contains(j, {"proj", "perspective"}) || any_word(w, {"p"});
  if (contains(j, {"normal", "inversetranspose", "invtrans", "transposeinverse"}) || any_word(w, {"nm", "n"}))
    return Rule{Role::normal_matrix, "'normal' or 'inverse transpose' in the name"};
  if (type != "mat4") return std::nullopt;
  if (any_word(w, {"mvp", "wvp"}) || (model && view && projection))
    return Rule{Role::model_view_projection, "a mat4 named for the model, view and projection together"};
  if (any_word(w, {"vp"}) || (view && projection))
    return Rule{Role::view_projection, "a mat4 named for the view and projection together"};
  if (any_word(w, {"mv"}) || (model && view))
    return Rule{Role::model_view, "a mat4 named for the model and view together"};
  if (projection) return Rule{Role::projection, "a mat4 named for the projection"};
  if (view) return Rule{Role::view, "a mat4 named for the view or camera"};
  if (model) return Rule{Role::model, "a mat4 named for the model or world"};
  return std::nullopt;
}

// A member of a light, or a uniform whose name says light.
std::optional<Rule> light_role(const std::string& type, const Parts& p) {
  const std::string& j = p.joined;
  const auto& w = p.member_words;
  const bool vector = type == "vec3" || type == "vec4";
  const bool scalar = type == "float";
  if (type == "int" && (contains(j, {"count", "num", "number", "used"}) || any_word(w, {"n"})))
    return Rule{Role::light_count, "an int that counts the lights"};
  if (vector && contains(j, {"pos"})) return Rule{Role::light_position, "a light's position"};
  if (vector && contains(j, {"spotdir", "axis"})) return Rule{Role::spot_direction, "a spot light's axis"};
  if (vector && contains(j, {"dir"})) return Rule{Role::light_direction, "a light's direction"};
  if (scalar && contains(j, {"cos"}) && contains(j, {"cut", "angle"}))
    return Rule{Role::spot_cos_cutoff, "the cosine of a spot light's cutoff"};
  if (scalar && contains(j, {"cutoff", "cut"}))
    return Rule{Role::spot_cos_cutoff, "a spot light's cutoff, taken as a cosine"};
  if (scalar && contains(j, {"angle", "deg"}))
    return Rule{Role::spot_cutoff_degrees, "a spot light's cone angle, in degrees"};
  if (scalar && contains(j, {"exponent", "exp", "falloff", "concentration"}))
    return Rule{Role::spot_exponent, "a spot light's exponent"};
  if (scalar && (contains(j, {"constant", "const"}) || any_word(w, {"kc", "c"})))
    return Rule{Role::attenuation_constant, "an attenuation's constant part"};
  if (scalar && (contains(j, {"linear", "lin"}) || any_word(w, {"kl"})))
    return Rule{Role::attenuation_linear, "an attenuation's linear part"};
  if (scalar && (contains(j, {"quadratic", "quad"}) || any_word(w, {"kq", "q"})))
    return Rule{Role::attenuation_quadratic, "an attenuation's quadratic part"};
  if (!vector && !scalar) return std::nullopt;
  if (contains(j, {"ambient", "amb"}) || any_word(w, {"la", "ia"}))
    return Rule{Role::light_ambient, "a light's ambient intensity"};
  if (contains(j, {"diffuse", "diff"}) || any_word(w, {"ld", "id"}))
    return Rule{Role::light_diffuse, "a light's diffuse intensity"};
  if (contains(j, {"specular", "spec"}) || any_word(w, {"ls", "is"}))
    return Rule{Role::light_specular, "a light's specular intensity"};
  if (contains(j, {"color", "colour", "intensity", "power", "rgb", "radiance"}) || any_word(w, {"l", "i"}) ||
      j == "light" || j == "lamp")
    return Rule{Role::light_colour, "a light's colour"};
  return std::nullopt;
}

// A material's value, the camera, or the object's colour.
std::optional<Rule> surface_role(const std::string& type, const Parts& p) {
  const std::string& j = p.joined;
  const auto& w = p.member_words;
  const bool vector = type == "vec3" || type == "vec4";
  const bool scalar = type == "float";
  if (type == "vec3" && (contains(j, {"eye", "camera", "cam", "viewer", "viewpos"}) ||
                         (contains(j, {"view"}) && contains(j, {"pos"}))))
    return Rule{Role::camera_position, "a vec3 named for the eye or camera"};
  if (scalar && (contains(j, {"shin", "gloss", "specularexponent", "specularpower", "specpower", "phongexp"}) ||
                 any_word(w, {"ns", "exponent", "power", "n", "alpha"})))
    return Rule{Role::shininess, "a float named for the highlight's exponent"};
  if (!vector && !scalar) return std::nullopt;
  if (contains(j, {"ambient", "amb"}) || any_word(w, {"ka"})) return Rule{Role::ka, "a material's ambient"};
  if (contains(j, {"diffuse", "diff", "albedo"}) || any_word(w, {"kd"})) return Rule{Role::kd, "a material's diffuse"};
  if (contains(j, {"specular", "spec"}) || any_word(w, {"ks"})) return Rule{Role::ks, "a material's specular"};
  if (contains(j, {"emission", "emissive", "emit"}) || any_word(w, {"ke"})) return Rule{Role::ke, "a material's emission"};
  if (vector && contains(j, {"color", "colour", "tint", "albedo", "base"}))
    return Rule{Role::object_colour, "a colour that is no light's"};
  return std::nullopt;
}

// The reflected uniforms as a task names them: an array of a plain type by its elements (a light
// array, up to kMaxGuessedSlots of them); anything else as it is.
std::vector<frontend::Variable> named_uniforms(const std::vector<frontend::Variable>& uniforms) {
  std::vector<frontend::Variable> out;
  for (const frontend::Variable& u : uniforms) {
    if (u.array_size <= 1) {
      out.push_back(u);
      continue;
    }
    for (int i = 0; i < std::min(u.array_size, kMaxGuessedSlots); ++i) {
      frontend::Variable element = u;
      element.name = u.name + "[" + std::to_string(i) + "]";
      element.array_size = 1;
      out.push_back(element);
    }
  }
  return out;
}

}  // namespace

Guesses guess(const frontend::Analysis& analysis) {
  Guesses out;
  std::map<std::string, int> slot_of;  // a light's owner ("uLamp", "lights[1]", "") -> its slot
  auto slot = [&](const Parts& p) {
    std::string key = p.owner;
    if (p.index >= 0) key += "[" + std::to_string(p.index) + "]";
    if (p.index >= 0 && p.owner.empty()) return p.index;  // lightposn[1]: the element's slot
    if (p.index >= 0) return p.index;                     // lights[1].position
    const auto found = slot_of.find(key);
    if (found != slot_of.end()) return found->second;
    const int next = static_cast<int>(slot_of.size());
    slot_of.emplace(key, next);
    return next;
  };
  for (const frontend::Variable& u : named_uniforms(analysis.uniforms)) {
    if (u.array_size > 1) continue;
    UniformGuess g{u.name, u.type, std::nullopt, 0, "", false};
    const Parts p = parts_of(u.name);
    const bool in_light = lightish(p.owner_words) || (p.owner.empty() && lightish(p.member_words)) ||
                          (!p.owner.empty() && any_word(p.member_words, {"la", "ld", "ls", "l"}) &&
                           !contains(p.owner, {"aterial", "mat"}));
    std::optional<Rule> rule;
    if (u.type == "mat4" || u.type == "mat3") rule = matrix_role(u.type, p);
    else if (in_light) rule = light_role(u.type, p);
    if (!rule && !in_light && u.type != "mat4" && u.type != "mat3") rule = surface_role(u.type, p);
    // An int that counts, whatever it says it counts (a homework framework's numused).
    if (!rule && u.type == "int" && contains(p.joined, {"count", "num", "used"}))
      rule = Rule{Role::light_count, "an int that counts: the lights the setup has"};
    // A direction toward the light (WebGL's u_reverseLightDirection) is not the way it travels.
    if (rule && rule->role == Role::light_direction &&
        (contains(p.joined, {"reverse", "tolight", "toward"}) || any_word(p.member_words, {"to"}))) {
      g.why = "it points toward the light, and light_direction is the way the light travels: negate it "
              "in the shader, or declare a vec4 light position (w = 0 for a directional light)";
      rule.reset();
    }
    if (rule) {
      g.role = rule->role;
      g.why = rule->why;
      if (rule->role == Role::light_position && u.type == "vec4")
        g.why += ", a vec4: the grader sets w = 1 for a point light and 0 for a directional one";
      if (spec::role_info(rule->role).per_light) g.light = slot(p);
    } else if (u.type == "bool" || u.type == "int") {
      g.fixed = true;
      g.why = "a switch or a count no role covers";
    }
    out.uniforms.push_back(std::move(g));
  }
  // A light's one colour beside its own ambient intensity lights the diffuse and specular terms
  // (the textbook's La and L); a direction beside a cutoff is a spot light's axis.
  for (UniformGuess& g : out.uniforms) {
    if (g.role == Role::light_colour && out.find(Role::light_ambient, g.light)) {
      g.role = Role::light_intensity;
      g.why = "a light's one intensity beside its own ambient one: for the diffuse and specular terms";
    }
    if (g.role == Role::light_direction &&
        (out.find(Role::spot_cos_cutoff, g.light) || out.find(Role::spot_cutoff_degrees, g.light))) {
      g.role = Role::spot_direction;
      g.why = "a direction beside a cutoff: the spot light's axis";
    }
  }
  // A role guessed twice: the first keeps it.
  for (std::size_t i = 0; i < out.uniforms.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (out.uniforms[i].role && out.uniforms[k].role == out.uniforms[i].role &&
          out.uniforms[k].light == out.uniforms[i].light) {
        out.uniforms[i].why = std::string("it looks like ") + spec::role_info(*out.uniforms[i].role).name +
                              ", which '" + out.uniforms[k].name + "' is already";
        out.uniforms[i].role.reset();
        break;
      }
  // Slots beyond the battery's lights are left out.
  std::erase_if(out.uniforms, [](const UniformGuess& g) {
    return g.role && spec::role_info(*g.role).per_light && g.light >= kMaxGuessedSlots;
  });
  for (const UniformGuess& g : out.uniforms)
    if (g.role && spec::role_info(*g.role).per_light) out.light_slots = std::max(out.light_slots, g.light + 1);
  out.slots.resize(static_cast<std::size_t>(out.light_slots));
  for (const UniformGuess& g : out.uniforms) {
    if (!g.role || !spec::role_info(*g.role).per_light) continue;
    SlotKinds& k = out.slots[static_cast<std::size_t>(g.light)];
    if (g.role == Role::light_position) {
      k.positioned = true;
      k.homogeneous = g.type == "vec4";
    }
    if (g.role == Role::light_direction) k.directed = true;
    if (g.role == Role::spot_direction || g.role == Role::spot_cos_cutoff || g.role == Role::spot_cutoff_degrees)
      k.spot = true;
    if (g.role == Role::attenuation_constant || g.role == Role::attenuation_linear ||
        g.role == Role::attenuation_quadratic)
      k.attenuated = true;
  }

  for (const frontend::Variable& a : analysis.attributes) {
    const Parts p = parts_of(a.name);
    const std::string& j = p.joined;
    std::optional<spec::Attribute> which;
    const char* why = "";
    // Named for a texture: the word "vertex" beside it does not make it a position ("VertexTexCoord").
    const bool textured = contains(j, {"texc", "texture", "uv"}) || any_word(p.member_words, {"st", "tex"});
    if (contains(j, {"tangent"}) || any_word(p.member_words, {"tan", "t"})) {
      which = spec::Attribute::tangent;
      why = "named for a tangent";
    } else if (contains(j, {"norm"}) || any_word(p.member_words, {"n"})) {
      which = spec::Attribute::normal;
      why = "named for a normal";
    } else if (contains(j, {"pos"}) || (!textured && any_word(p.member_words, {"p", "vertex", "vert"}))) {
      which = spec::Attribute::position;
      why = "named for a position";
    } else if (contains(j, {"texc", "uv", "coord", "texture"}) || any_word(p.member_words, {"st", "tex"})) {
      which = spec::Attribute::texcoord;
      why = "named for texture coordinates";
    }
    const bool taken = which && std::any_of(out.attributes.begin(), out.attributes.end(),
                                            [&](const AttributeGuess& g) { return g.attribute == *which; });
    if (which && !taken) out.attributes.push_back({*which, a.name, why});
    else out.unknown_attributes.push_back(a.name);
  }
  if (!analysis.outputs.empty()) out.output = analysis.outputs.front().name;
  return out;
}

}  // namespace grader::init
