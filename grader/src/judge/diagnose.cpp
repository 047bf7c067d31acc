#include "judge/diagnose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <tuple>

#include "core/stage_times.h"
#include "judge/rules.h"

namespace grader::judge {
namespace {

struct Candidate {
  std::size_t mistake;
  std::string value;     // its parameter's value; empty without a parameter
  double agreement;      // the worst over the renders of every term it makes wrong
  bool same_terms;       // makes exactly the terms wrong that the submission has wrong
  // On the full picture, to break ties: made only when a tie asks for it (picture_of), since a
  // candidate that agrees on its terms is most often the only one, and the full pictures of every
  // setup are as many renders and comparisons again.
  std::optional<PictureAgreement> picture;
};

// The candidate's agreement on the full picture of every setup (judge::picture_agreement), made
// once. Its full renders exist whenever its terms' did (the same program draws them); should one
// not, the picture agrees nowhere.
const PictureAgreement& picture_of(const spec::Task& task, const std::vector<SetupRenders>& renders,
                                   MistakeRenders& mistakes, Candidate& c) {
  if (c.picture) return *c.picture;
  const plan::Pass full = plan::full_pass();
  std::vector<std::pair<const Image*, const Image*>> pictures;
  for (std::size_t s = 0; s < renders.size(); ++s) {
    const PassRender* submission_full = renders[s].find(full.name);
    const Image* expected_full = submission_full ? mistakes.mistake_render(c.mistake, c.value, s, full) : nullptr;
    if (!expected_full) return *(c.picture = PictureAgreement{});
    pictures.emplace_back(&submission_full->submission, expected_full);
  }
  StageTimer diagnose_timer(&StageTimes::diagnose);
  return *(c.picture = picture_agreement(task, pictures));
}

// Whether `a` explains the submission better than `b`: the one that makes exactly the submission's
// wrong terms wrong, then the better agreement on them, then on the full picture (made only here).
bool better(const spec::Task& task, const std::vector<SetupRenders>& renders, MistakeRenders& mistakes,
            Candidate& a, Candidate& b) {
  if (a.same_terms != b.same_terms) return a.same_terms;
  if (a.agreement != b.agreement) return a.agreement > b.agreement;
  return picture_of(task, renders, mistakes, a).mean > picture_of(task, renders, mistakes, b).mean;
}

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
// the only one whose picture agrees within tolerance in every setup; else, when none does, the
// one whose picture agrees in three quarters of the `setups` where the next agrees in half as
// many at most; else the one that agrees on at least half the object where the next agrees on a
// quarter of it less.
// Renders that a second mistake spoils in part still confirm the right one that way.
std::optional<std::size_t> confirmed_by_picture(const std::vector<Candidate>& lookalikes, std::size_t setups) {
  std::optional<std::size_t> matching;
  std::size_t matches = 0;
  for (std::size_t i = 0; i < lookalikes.size(); ++i)
    if (lookalikes[i].picture->matches && matches++ == 0) matching = i;
  if (matches == 1) return matching;
  if (matches > 1 || lookalikes.empty()) return std::nullopt;
  // Setup by setup: the one whose picture agrees in at least three quarters of the setups, where
  // no other agrees in more than half as many (a second mistake may spoil a few setups for all).
  std::vector<std::size_t> by_setups(lookalikes.size());
  for (std::size_t i = 0; i < lookalikes.size(); ++i) by_setups[i] = i;
  std::stable_sort(by_setups.begin(), by_setups.end(), [&](std::size_t a, std::size_t b) {
    return lookalikes[a].picture->setups_matching > lookalikes[b].picture->setups_matching;
  });
  const std::size_t most = lookalikes[by_setups.front()].picture->setups_matching;
  const std::size_t next = by_setups.size() > 1 ? lookalikes[by_setups[1]].picture->setups_matching : 0;
  if (4 * most >= 3 * setups && 2 * next <= most) return by_setups.front();
  std::vector<const Candidate*> by_picture;
  for (const Candidate& c : lookalikes) by_picture.push_back(&c);
  std::stable_sort(by_picture.begin(), by_picture.end(),
                   [](const Candidate* a, const Candidate* b) { return a->picture->mean > b->picture->mean; });
  const Candidate& top = *by_picture.front();
  if (top.picture->mean < 0.5) return std::nullopt;
  if (by_picture.size() > 1 && top.picture->mean - by_picture[1]->picture->mean < 0.25) return std::nullopt;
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
      const Image* expected = renders.mistake_render(c.mistake, c.value, s, close_up);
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

// How well mistake `m`, its parameter at `value`, explains the submission, or nothing when some
// render disagrees. Term by term and setup by setup, so that a mistake that disagrees early costs
// no more renders, loads or memory; the finding's own term (`first`) first, where most candidates fail.
std::optional<Candidate> judge_mistake(const spec::Task& task, const std::vector<SetupRenders>& renders,
                                       const std::set<spec::Term>& wrong_terms, MistakeRenders& mistakes,
                                       std::size_t m, const std::string& value, spec::Term first) {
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
      const Image* expected = submission ? mistakes.mistake_render(m, value, s, pass) : nullptr;
      if (!expected) return std::nullopt;
      StageTimer diagnose_timer(&StageTimes::diagnose);
      const std::optional<double> here = mistake_agreement(task, term, {{&submission->submission, expected}});
      if (!here) return std::nullopt;
      agreement = std::min(agreement, *here);
    }
  }
  if (renders.empty() || mistake.terms.empty()) return std::nullopt;
  const std::set<spec::Term> terms(mistake.terms.begin(), mistake.terms.end());
  return Candidate{m, value, agreement, terms == wrong_terms, std::nullopt};
}

// The squared distance of two renders of one pass: per covered pixel and channel, values capped
// at 1 (as a term alone is judged, docs/judging.md section 3); a pixel only one covers, or NaN in
// one only, counts as far as a channel can be.
double distance(const Image& a, const Image& b) {
  double sum = 0;
  const std::size_t pixels = std::min(a.pixel_count(), b.pixel_count());
  for (std::size_t i = 0; i < pixels; ++i) {
    if (a.covered[i] != b.covered[i]) {
      sum += 3.0;
      continue;
    }
    if (!a.covered[i]) continue;
    for (int c = 0; c < 3; ++c) {
      const float x = a.rgba[i * 4 + c], y = b.rgba[i * 4 + c];
      if (std::isnan(x) || std::isnan(y)) {
        sum += std::isnan(x) == std::isnan(y) ? 0.0 : 1.0;
        continue;
      }
      const double d = std::clamp(x, -1.0f, 1.0f) - std::clamp(y, -1.0f, 1.0f);
      sum += d * d;
    }
  }
  return sum;
}

}  // namespace

std::optional<std::string> fit_parameter(const spec::Task& task, const std::vector<SetupRenders>& renders,
                                         MistakeRenders& mistakes, std::size_t m) {
  const spec::Mistake& mistake = task.mistakes[m];
  if (!mistake.parameter || !mistake.parameter->numeric || renders.empty()) return std::nullopt;
  const spec::MistakeParameter& parameter = *mistake.parameter;
  // The evidence: the setups where the submission's renders of the mistake's terms are farthest
  // from the reference's (the fit is then checked on every setup by judge_mistake).
  std::vector<plan::Pass> passes;
  for (spec::Term term : mistake.terms)
    passes.push_back(term == spec::Term::geometry ? plan::full_pass() : plan::isolated_pass(term));
  std::vector<std::pair<double, std::size_t>> by_evidence;
  for (std::size_t s = 0; s < renders.size(); ++s) {
    double d = 0;
    for (const plan::Pass& pass : passes)
      if (const PassRender* r = renders[s].find(pass.name)) d += distance(r->submission, r->reference);
    by_evidence.emplace_back(d, s);
  }
  std::stable_sort(by_evidence.begin(), by_evidence.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  by_evidence.resize(std::min<std::size_t>(by_evidence.size(), kFitSetups));
  // A wide range of positive numbers (a unit, a scale) is searched by its logarithm.
  const bool logarithmic = spec::searched_by_logarithm(parameter);
  const auto to_value = [&](double t) { return logarithmic ? std::exp(t) : t; };
  const double low = logarithmic ? std::log(parameter.low) : parameter.low;
  const double high = logarithmic ? std::log(parameter.high) : parameter.high;
  std::map<std::string, double> seen;  // by the value as GLSL spells it
  const auto cost = [&](double t) -> double {
    const std::string value = spec::glsl_float(to_value(t));
    if (auto found = seen.find(value); found != seen.end()) return found->second;
    double sum = 0;
    for (const auto& [evidence, s] : by_evidence)
      for (const plan::Pass& pass : passes) {
        const PassRender* r = renders[s].find(pass.name);
        const Image* expected = r ? mistakes.mistake_render(m, value, s, pass) : nullptr;
        if (!expected) return seen[value] = std::numeric_limits<double>::infinity();
        StageTimer diagnose_timer(&StageTimes::diagnose);
        sum += distance(r->submission, *expected);
      }
    return seen[value] = sum;
  };
  // A grid over the range and the listed values, then a golden-section search between the
  // neighbours of the best.
  std::vector<double> grid;
  for (int i = 0; i < kFitGrid; ++i) grid.push_back(low + (high - low) * i / (kFitGrid - 1));
  for (const std::string& listed : parameter.values) {
    const double v = std::strtod(listed.c_str(), nullptr);
    grid.push_back(logarithmic ? std::log(v) : v);
  }
  std::sort(grid.begin(), grid.end());
  std::size_t best = 0;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (cost(grid[i]) < cost(grid[best])) best = i;
  if (!std::isfinite(cost(grid[best]))) return std::nullopt;
  double a = grid[best == 0 ? 0 : best - 1], b = grid[std::min(best + 1, grid.size() - 1)];
  constexpr double kGolden = 0.6180339887498949;
  double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a);
  double best_t = grid[best];
  for (int i = 0; i < kFitSteps && b - a > 1e-9; ++i) {
    if (cost(x1) < cost(x2)) {
      b = x2;
      x2 = x1;
      x1 = b - kGolden * (b - a);
    } else {
      a = x1;
      x1 = x2;
      x2 = a + kGolden * (b - a);
    }
    for (double t : {x1, x2})
      if (cost(t) < cost(best_t)) best_t = t;
  }
  // Students write round numbers (100, 57.3): the best rounded to one, two and three digits.
  const double found = to_value(best_t);
  for (int digits = 1; digits <= 3; ++digits) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*g", digits, found);
    const double round = std::strtod(text, nullptr);
    if (round < parameter.low || round > parameter.high || (logarithmic && round <= 0)) continue;
    const double t = logarithmic ? std::log(round) : round;
    if (cost(t) <= cost(best_t)) best_t = t;
  }
  return spec::glsl_float(to_value(best_t));
}

namespace {

// The values a mistake is judged at: none without a parameter, each word, or the fitted number
// and the listed ones.
std::vector<std::string> values_to_judge(const spec::Task& task, const std::vector<SetupRenders>& renders,
                                         MistakeRenders& mistakes, std::size_t m) {
  const spec::Mistake& mistake = task.mistakes[m];
  if (!mistake.parameter) return {std::string()};
  std::vector<std::string> values = mistake.parameter->values;
  if (mistake.parameter->numeric)
    if (std::optional<std::string> fitted = fit_parameter(task, renders, mistakes, m))
      if (std::find(values.begin(), values.end(), *fitted) == values.end()) values.insert(values.begin(), *fitted);
  return values;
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
    std::vector<Candidate*> agreeing;  // into `judged`, in the library's order
    for (std::size_t m = 0; m < task.mistakes.size(); ++m) {
      const spec::Mistake& mistake = task.mistakes[m];
      if (std::find(mistake.terms.begin(), mistake.terms.end(), *term) == mistake.terms.end()) continue;
      // A mistake that would make a term wrong that the submission has right cannot be it.
      const bool within = std::all_of(mistake.terms.begin(), mistake.terms.end(),
                                      [&](spec::Term t) { return wrong_terms.contains(t); });
      if (!within) continue;
      auto found = judged.find(m);
      if (found == judged.end()) {
        // Of a family, the value that agrees best stands for the mistake.
        std::optional<Candidate> best;
        for (const std::string& value : values_to_judge(task, renders, mistakes, m)) {
          std::optional<Candidate> c = judge_mistake(task, renders, wrong_terms, mistakes, m, value, *term);
          if (c && (!best || better(task, renders, mistakes, *c, *best))) best = std::move(c);
        }
        found = judged.emplace(m, std::move(best)).first;
      }
      if (found->second) agreeing.push_back(&*found->second);
    }
    if (agreeing.empty()) continue;
    const auto is_better = [&](Candidate* a, Candidate* b) { return better(task, renders, mistakes, *a, *b); };
    if (!blank_evidence(task, renders, *term)) {
      // The best; of equals, the first in the library.
      Candidate* best = agreeing.front();
      for (Candidate* c : agreeing)
        if (c != best && is_better(c, best)) best = c;
      explain_with_mistake(task, finding, task.mistakes[best->mistake], best->value, best->agreement);
      continue;
    }
    // A tie is not evidence: on a blank render only the whole picture can confirm one mistake
    // (confirmed_by_picture), and for geometry, whose evidence is the whole picture, only the
    // close-up (agreeing_on_close_up). Else the finding names none and lists the look-alikes,
    // best first (of equals, the first in the library).
    for (Candidate* c : agreeing) picture_of(task, renders, mistakes, *c);
    std::stable_sort(agreeing.begin(), agreeing.end(), is_better);
    const Candidate& best = *agreeing.front();
    std::vector<Candidate> tied;
    for (const Candidate* c : agreeing)
      if (c->same_terms == best.same_terms) tied.push_back(*c);
    if (*term == spec::Term::geometry) {
      // The one whose close-up agrees, when the close-up draws something; when it draws
      // nothing either, the mistakes that agree are still a tie.
      const std::optional<CloseUp> close = agreeing_on_close_up(task, renders.size(), mistakes, tied);
      if (close && close->drawn && close->agreeing.size() == 1) {
        const Candidate& only = close->agreeing.front();
        explain_with_mistake(task, finding, task.mistakes[only.mistake], only.value, only.agreement);
        continue;
      }
      if (close) tied = close->agreeing;
    } else if (const std::optional<std::size_t> confirmed = confirmed_by_picture(tied, renders.size())) {
      explain_with_mistake(task, finding, task.mistakes[tied[*confirmed].mistake], tied[*confirmed].value,
                           tied[*confirmed].agreement);
      continue;
    }
    std::vector<const spec::Mistake*> lookalikes;
    for (const Candidate& c : tied) lookalikes.push_back(&task.mistakes[c.mistake]);
    list_lookalikes(finding, lookalikes);
  }
}

}  // namespace grader::judge
