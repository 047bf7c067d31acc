// A highlight whose exponent each student picks ([interface] free = [..., "shininess"]): the
// exponent (and a free specular strength with it) is fitted to the submission's specular renders
// against the CPU oracle's highlight at each candidate exponent; when the fitted highlight is
// within tolerance in every setup, the term is right (docs/judging.md section 13).
#pragma once

#include <vector>

#include "judge/judge.h"
#include "session/render_store.h"

namespace grader::runner {

// When the specular verdict is wrong and a fitted exponent explains it: the verdict made right
// (TermFault::chosen, with the exponent and the factor), its error findings replaced by the note,
// and `judgement.passed` recomputed. Returns whether it did.
bool fit_free_exponent(const spec::Task& task, RenderStore& store, const std::vector<judge::SetupRenders>& renders,
                       judge::Judgement& judgement);

}  // namespace grader::runner
