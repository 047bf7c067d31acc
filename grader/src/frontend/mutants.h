// Mutants of a pair of shaders: each is the pair with one minimal edit that models what
// students get wrong (drop a clamp, negate a vector, drop a normalize, swap two uniforms of
// different terms, ...). The sites are found on the shader's syntax as frontend/glsl_syntax reads
// it from the text (glslang's installed headers offer no syntax tree), each edit placed at the
// places of its tokens, so that a mutant differs from the original in that one place only.
#pragma once

#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "spec/task.h"

namespace grader::frontend {

// The operators, as reports name them.
enum class MutationOperator {
  drop_clamp,        // max(x, 0.0) -> x, min and clamp alike
  drop_normalize,    // normalize(x) -> (x)
  negate_vector,     // a vector argument of dot() or reflect() negated
  reflect_sign,      // reflect(-l, n) -> reflect(l, n), and reflect(i, n) -> reflect(-(i), n)
  swap_uniform,      // a uniform of one term or role read where another of its type is meant
  uniform_constant,  // a uniform replaced by a constant of its type
  drop_summand,      // one vector operand of a sum replaced by zero
  term_twice,        // one vector operand of a sum doubled
  scale_term,        // one vector operand of a sum scaled by 0.9 or 0.75
  replace_exponent,  // the exponent of pow() replaced by 1.0
  move_to_vertex,    // a call of the fragment stage that reads only vertex outputs, uniforms and
                     // constants computed in the vertex stage instead and interpolated
                     // (normalize(vNormal) per vertex), the outermost such call
};
const char* operator_name(MutationOperator op);
const std::vector<MutationOperator>& all_operators();

struct Mutant {
  MutationOperator op;
  int stage = 1;  // 0 vertex, 1 fragment: the stage of the edit (move_to_vertex changes both)
  int line = 0;   // where the edit starts, in that stage's file (1-based)
  int column = 0;
  std::string before, after;     // the text replaced, and what replaces it
  std::string vertex, fragment;  // the two files of the mutant
  // "fragment line 51: max(nDotL, 0.0) -> nDotL"
  std::string description() const;
};

// The mutants of `vertex` and `fragment` (which must compile), in a fixed order. The task's
// interface says which uniforms carry which role and term: a swap exchanges two uniforms of
// the same type whose roles differ in term (ka for kd) or in what they are (a light's
// position for its direction).
std::vector<Mutant> generate_mutants(const ShaderFile& vertex, const ShaderFile& fragment,
                                     const spec::Interface& interface);

}  // namespace grader::frontend
