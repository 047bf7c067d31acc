#include "judge/diagnose.h"

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>

#include "core/stage_times.h"

namespace grader::judge {
namespace {

struct Candidate {
  std::size_t mistake;
  double agreement;  // the worst over the renders of every term it makes wrong
  double picture;    // on the full picture, to break ties
  bool same_terms;   // makes exactly the terms wrong that the submission has wrong
  auto key() const { return std::make_tuple(same_terms, agreement, picture); }
};

// How well mistake `m` explains the submission, or nothing when some render disagrees.
// Term by term and setup by setup, so that a mistake that disagrees early costs no more
// renders, loads or memory; the finding's own term (`first`) first, where most candidates fail.
std::optional<Candidate> judge_mistake(const spec::Task& task, const std::vector<SetupRenders>& renders,
                                       const std::set<spec::Term>& wrong_terms, MistakeRenders& mistakes,
                                       std::size_t m, spec::Term first) {
  const spec::Mistake& mistake = task.mistakes[m];
  const plan::Pass full = plan::full_pass();
  double agreement = 1.0;
  std::vector<spec::Term> order{first};
  for (spec::Term term : mistake.terms)
    if (term != first) order.push_back(term);
  for (spec::Term term : order) {
    const plan::Pass pass = term == spec::Term::geometry ? full : plan::isolated_pass(term);
    for (std::size_t s = 0; s < renders.size(); ++s) {
      const PassRender* submission = renders[s].find(pass.name);
      const Image* expected = submission ? mistakes.mistake_render(m, s, pass) : nullptr;
      if (!expected) return std::nullopt;
      StageTimer diagnose_timer(&StageTimes::diagnose);
      const std::optional<double> here = mistake_agreement(task, term, {{&submission->submission, expected}});
      if (!here) return std::nullopt;
      agreement = std::min(agreement, *here);
    }
  }
  std::vector<std::pair<const Image*, const Image*>> pictures;
  for (std::size_t s = 0; s < renders.size(); ++s) {
    const PassRender* submission_full = renders[s].find(full.name);
    const Image* expected_full = submission_full ? mistakes.mistake_render(m, s, full) : nullptr;
    if (!expected_full) return std::nullopt;
    pictures.emplace_back(&submission_full->submission, expected_full);
  }
  if (renders.empty() || mistake.terms.empty()) return std::nullopt;
  StageTimer diagnose_timer(&StageTimes::diagnose);
  const std::set<spec::Term> terms(mistake.terms.begin(), mistake.terms.end());
  return Candidate{m, agreement, picture_agreement(task, pictures), terms == wrong_terms};
}

}  // namespace

void explain_findings(const spec::Task& task, const std::vector<SetupRenders>& renders,
                      const std::set<spec::Term>& wrong_terms, MistakeRenders& mistakes,
                      std::vector<Finding>& findings) {
  std::map<std::size_t, std::optional<Candidate>> judged;  // each mistake is judged once
  for (Finding& finding : findings) {
    // Only a term's own verdict ("diffuse.negative"), not a finding that merely names the term.
    const auto* code = std::get_if<TermFaultCode>(&finding.code);
    if (finding.severity != Severity::error || !code || finding.term != code->term) continue;
    const std::optional<spec::Term> term = code->term;
    std::optional<Candidate> best;
    for (std::size_t m = 0; m < task.mistakes.size(); ++m) {
      const spec::Mistake& mistake = task.mistakes[m];
      if (std::find(mistake.terms.begin(), mistake.terms.end(), *term) == mistake.terms.end()) continue;
      // A mistake that would make a term wrong that the submission has right cannot be it.
      const bool within = std::all_of(mistake.terms.begin(), mistake.terms.end(),
                                      [&](spec::Term t) { return wrong_terms.contains(t); });
      if (!within) continue;
      auto found = judged.find(m);
      if (found == judged.end())
        found = judged.emplace(m, judge_mistake(task, renders, wrong_terms, mistakes, m, *term)).first;
      const std::optional<Candidate>& candidate = found->second;
      if (candidate && (!best || candidate->key() > best->key())) best = candidate;
    }
    if (best) explain_with_mistake(finding, task.mistakes[best->mistake], best->agreement);
  }
}

}  // namespace grader::judge
