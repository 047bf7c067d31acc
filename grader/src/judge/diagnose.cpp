#include "judge/diagnose.h"

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>

#include "core/stage_times.h"
#include "judge/rules.h"

namespace grader::judge {
namespace {

struct Candidate {
  std::size_t mistake;
  double agreement;      // the worst over the renders of every term it makes wrong
  double picture;        // on the full picture, to break ties
  bool picture_matches;  // the full picture agrees within tolerance in every setup
  bool same_terms;       // makes exactly the terms wrong that the submission has wrong
  auto key() const { return std::make_tuple(same_terms, agreement, picture); }
};

// Whether the submission's render that a mistake of `term` is matched on is, as far as matching
// can tell, blank in every setup: a black render would agree with the term alone (no more than
// max_fail_fraction of it lit), or, for geometry, nothing is on screen. Every mistake that leaves
// it dark then agrees with it, so that agreement is no evidence.
bool blank_evidence(const spec::Task& task, const std::vector<SetupRenders>& renders, spec::Term term) {
  const plan::Pass pass = term == spec::Term::geometry ? plan::full_pass() : plan::isolated_pass(term);
  const spec::Tolerance& tolerance = tolerance_of(task, term);
  for (const SetupRenders& setup : renders) {
    const PassRender* render = setup.find(pass.name);
    if (render == nullptr) return false;
    const Image& image = render->submission;
    std::size_t covered = 0, lit = 0;
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
      if (!image.covered[i]) continue;
      ++covered;
      if (term == spec::Term::geometry || magnitude(image, i) > tolerance.absolute) ++lit;
    }
    if (term == spec::Term::geometry
            ? lit > 0
            : static_cast<double>(lit) > tolerance.max_fail_fraction * static_cast<double>(covered))
      return false;
  }
  return !renders.empty();
}

// Of the look-alikes of a blank render (sorted best first), the one its full picture confirms:
// the only one whose picture agrees within tolerance in every setup, else, when none does, the
// one that agrees on at least half the object where the next agrees on a quarter of it less.
// Renders that a second mistake spoils in part still confirm the right one that way.
std::optional<std::size_t> confirmed_by_picture(const std::vector<Candidate>& lookalikes) {
  std::optional<std::size_t> matching;
  std::size_t matches = 0;
  for (std::size_t i = 0; i < lookalikes.size(); ++i)
    if (lookalikes[i].picture_matches && matches++ == 0) matching = i;
  if (matches == 1) return matching;
  if (matches > 1 || lookalikes.empty()) return std::nullopt;
  std::vector<const Candidate*> by_picture;
  for (const Candidate& c : lookalikes) by_picture.push_back(&c);
  std::stable_sort(by_picture.begin(), by_picture.end(),
                   [](const Candidate* a, const Candidate* b) { return a->picture > b->picture; });
  const Candidate& top = *by_picture.front();
  if (top.picture < 0.5) return std::nullopt;
  if (by_picture.size() > 1 && top.picture - by_picture[1]->picture < 0.25) return std::nullopt;
  return static_cast<std::size_t>(&top - lookalikes.data());
}

// Geometry that puts nothing on screen: every mistake that draws nothing agrees with it, and
// so does its full picture (the evidence itself), so the look-alikes are told apart by the
// close-up (plan::close_up_pass), which a skipped projection cannot push out of view.
struct CloseUp {
  std::vector<Candidate> agreeing;  // whose close-up agrees with the submission's in every setup
  bool drawn = false;               // the submission's close-up has something on screen
};
std::optional<CloseUp> agreeing_on_close_up(const spec::Task& task, std::size_t setups,
                                            MistakeRenders& renders,
                                            const std::vector<Candidate>& lookalikes) {
  const plan::Pass close_up = plan::close_up_pass();
  CloseUp result;
  std::vector<Image> submission;
  for (std::size_t s = 0; s < setups; ++s) {
    const Image* image = renders.submission_render(s, close_up);
    if (image == nullptr) return std::nullopt;
    result.drawn = result.drawn || image->any_covered();
    submission.push_back(*image);
  }
  for (Candidate c : lookalikes) {
    double agreement = 1.0;
    for (std::size_t s = 0; s < setups && agreement > 0; ++s) {
      const Image* expected = renders.mistake_render(c.mistake, s, close_up);
      StageTimer diagnose_timer(&StageTimes::diagnose);
      const std::optional<double> here =
          expected ? mistake_agreement(task, spec::Term::geometry, {{&submission[s], expected}})
                   : std::nullopt;
      agreement = here ? std::min(agreement, *here) : 0.0;
    }
    if (agreement > 0) {
      c.agreement = agreement;
      result.agreeing.push_back(c);
    }
  }
  std::stable_sort(result.agreeing.begin(), result.agreeing.end(),
                   [](const Candidate& a, const Candidate& b) { return a.agreement > b.agreement; });
  return result;
}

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
  const PictureAgreement picture = picture_agreement(task, pictures);
  return Candidate{m, agreement, picture.mean, picture.matches, terms == wrong_terms};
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
    std::vector<Candidate> agreeing;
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
      if (found->second) agreeing.push_back(*found->second);
    }
    if (agreeing.empty()) continue;
    // Best first; of equals, the first in the library.
    std::stable_sort(agreeing.begin(), agreeing.end(),
                     [](const Candidate& a, const Candidate& b) { return a.key() > b.key(); });
    const Candidate& best = agreeing.front();
    if (!blank_evidence(task, renders, *term)) {
      explain_with_mistake(task, finding, task.mistakes[best.mistake], best.agreement);
      continue;
    }
    // A tie is not evidence: on a blank render only the whole picture can confirm one mistake
    // (confirmed_by_picture), and for geometry, whose evidence is the whole picture, only the
    // close-up (agreeing_on_close_up). Else the finding names none and lists the look-alikes.
    std::vector<Candidate> tied;
    for (const Candidate& c : agreeing)
      if (c.same_terms == best.same_terms) tied.push_back(c);
    if (*term == spec::Term::geometry) {
      // The one whose close-up agrees, when the close-up draws something; when it draws
      // nothing either, the mistakes that agree are still a tie.
      const std::optional<CloseUp> close = agreeing_on_close_up(task, renders.size(), mistakes, tied);
      if (close && close->drawn && close->agreeing.size() == 1) {
        const Candidate& only = close->agreeing.front();
        explain_with_mistake(task, finding, task.mistakes[only.mistake], only.agreement);
        continue;
      }
      if (close) tied = close->agreeing;
    } else if (const std::optional<std::size_t> confirmed = confirmed_by_picture(tied)) {
      explain_with_mistake(task, finding, task.mistakes[tied[*confirmed].mistake],
                           tied[*confirmed].agreement);
      continue;
    }
    std::vector<const spec::Mistake*> lookalikes;
    for (const Candidate& c : tied) lookalikes.push_back(&task.mistakes[c.mistake]);
    list_lookalikes(finding, lookalikes);
  }
}

}  // namespace grader::judge
