// `grader init`'s task file: the guessed interface, a lighting model, and the standard battery of
// scenes and light setups (docs/init.md section 3), written as the text of a task.toml that
// spec::parse_task reads like any other. Pure: no file is written here.
#pragma once

#include <string>
#include <vector>

#include "init/guess.h"
#include "spec/task.h"

namespace grader::init {

// What the text says beyond the guesses: the choices the oracle makes (space, model, terms).
struct Draft {
  std::string name;
  std::string vertex_file, fragment_file;
  spec::GlslVersion glsl;
  spec::Space space = spec::Space::view;
  spec::Model model;
  std::vector<spec::Term> terms;  // the judged lighting terms
  // Roles the reference holds in its shader: kd (the lecture's diffuse term, 1) and a headlight's
  // white light_colour.
  std::vector<spec::Role> constants;
  bool headlight_light = false;  // a light at the camera that no uniform places
  // Under [model], what the oracle found (a comment).
  std::string model_note;
};

// The task.toml text.
std::string task_text(const Guesses& guesses, const Draft& draft);

// The lighting terms and constants the guessed roles allow, before the oracle picks among them:
// each term whose coefficient has a uniform; the diffuse term with kd = 1 held in the shader
// where a light is placed and no diffuse coefficient is declared.
struct TermChoice {
  std::vector<spec::Term> terms;
  std::vector<spec::Role> constants;
};
std::vector<TermChoice> term_choices(const Guesses& guesses, bool headlight_light);

}  // namespace grader::init
