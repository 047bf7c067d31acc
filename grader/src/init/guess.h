// `grader init`'s first step: the role of each uniform and attribute a reference reads, guessed
// from its name, its type and where it sits (a struct member, an array element), across the
// spellings courses use (docs/init.md lists them). Pure: reflection in, guesses out.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "spec/task.h"

namespace grader::init {

// One reflected uniform (an array's element for a light array) and what it was taken for.
struct UniformGuess {
  std::string name;  // the GLSL name as a task file declares it ("lights[1].position", "uKd")
  std::string type;
  std::optional<spec::Role> role;  // none: could not guess
  int light = 0;                   // the light slot, for a per-light role
  std::string why;                 // what it was guessed from, for the comment beside it
  // An int no role covers: a switch or a count the task sets to one value.
  bool fixed = false;
};

struct AttributeGuess {
  spec::Attribute attribute = spec::Attribute::position;
  std::string name;
  std::string why;
};

// What each light slot can be, from the roles it has.
struct SlotKinds {
  bool positioned = false;   // light_position
  bool homogeneous = false;  // a vec4 position: point and directional lights both
  bool directed = false;     // light_direction
  bool spot = false;         // spot roles
  bool attenuated = false;   // attenuation roles
};

struct Guesses {
  std::vector<UniformGuess> uniforms;
  std::vector<AttributeGuess> attributes;
  std::vector<std::string> unknown_attributes;  // inputs no attribute key fits
  std::string output;                           // the colour output
  int light_slots = 0;
  std::vector<SlotKinds> slots;

  const UniformGuess* find(spec::Role role, int light = 0) const;
  bool has(spec::Role role) const;
};

// Light slots beyond this many are left undeclared (a light array of ten: the battery lights two).
inline constexpr int kMaxGuessedSlots = 2;

Guesses guess(const frontend::Analysis& analysis);

// The name split into lower-case words: "uLightDirection" -> light, direction;
// "u_worldViewProjection" -> world, view, projection; "MVP" -> mvp. Exposed for tests.
std::vector<std::string> words(const std::string& name);

}  // namespace grader::init
