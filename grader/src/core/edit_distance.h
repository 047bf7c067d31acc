// How far apart two words are, for "did you mean": a mistyped command, uniform or attribute.
#pragma once

#include <cstddef>
#include <string>

namespace grader {

// The edits (insertions, deletions, substitutions) that turn a into b (Levenshtein).
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace grader
