#include "report/score.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace grader::report {
namespace {

// A term whose render shows no light in any setup, or whose finding says it is missing: the
// setups it is right in are those where it has nothing to show.
bool absent(const TermReport& term) {
  return term.fault == TermFault::missing ||
         std::all_of(term.setups.begin(), term.setups.end(), [](const SetupFigures& s) { return s.dark; });
}

// Why a wrong term earns nothing whatever the rule, for people; none when its figures measure
// it. Absent, judged in no setup, wrong only beside another term (its comparison is the pair's),
// blamed for light no uniform controls (the dark pass's), or the geometry, which is a gate for
// the lighting rather than a term of it.
const char* unmeasured(const Report& report, const TermReport& term) {
  if (term.status == TermStatus::untested) return "not tested";
  if (term.status == TermStatus::ok) return "an error names it";
  if (term.term == spec::Term::geometry) return "the object is not where it should be";
  if (term.setups.empty()) return "judged in no setup";
  if (absent(term)) return "no light where it should show";
  if (term.fault == TermFault::wrong_together || term.fault == TermFault::hidden_negative)
    return "wrong only in the sum with another term";
  const bool uncontrolled =
      std::any_of(report.findings.begin(), report.findings.end(), [&](const Finding& f) {
        return f.severity == Severity::error && f.term == term.term &&
               f.code == FindingCode{Rule::light_uncontrolled};
      });
  return uncontrolled ? "light that no uniform controls" : nullptr;
}

double partial_credit(const Report& report, const TermReport& term) {
  if (unmeasured(report, term) != nullptr) return 0.0;
  double loss = 0;
  for (const SetupFigures& setup : term.setups) loss += setup_loss(setup, report.score_rule);
  const double credit = 1.0 - loss / static_cast<double>(term.setups.size());
  return std::clamp(credit, 0.0, report.score_rule.most);
}

}  // namespace

bool named_by_error(const Report& report, std::optional<spec::Term> term) {
  return std::any_of(report.findings.begin(), report.findings.end(),
                     [&](const Finding& f) { return f.severity == Severity::error && f.term == term; });
}

double setup_loss(const SetupFigures& setup, const spec::ScoreRule& rule) {
  if (!setup.wrong) return 0.0;
  if (setup.lost) return 1.0;
  return std::min(1.0, setup.share / rule.widely) * std::min(1.0, setup.error / rule.far);
}

std::vector<double> term_credits(const Report& report) {
  std::vector<double> credits;
  for (const TermReport& term : report.terms) {
    double credit = 0;
    if (term.status == TermStatus::ok && !named_by_error(report, term.term))
      credit = 1;
    else if (report.score_rule.credit == spec::Credit::partial)
      credit = partial_credit(report, term);
    // To the thousandth, as the report writes it, so that the score follows from the report's figures.
    credits.push_back(std::round(credit * 1000) / 1000);
  }
  const bool unblamed = named_by_error(report, std::nullopt);
  const bool all_earned = std::all_of(credits.begin(), credits.end(), [](double c) { return c == 1; });
  if (unblamed && all_earned) {
    std::size_t docked = report.terms.size();
    for (std::size_t i = 0; i < report.terms.size(); ++i)
      if (report.terms[i].weight > 0 &&
          (docked == report.terms.size() || report.terms[i].weight < report.terms[docked].weight))
        docked = i;
    if (docked < credits.size()) credits[docked] = 0;
  }
  return credits;
}

std::vector<bool> earned_terms(const Report& report) {
  std::vector<bool> earned;
  for (double credit : term_credits(report)) earned.push_back(credit == 1);
  return earned;
}

double score_of(const Report& report) {
  const std::vector<double> credits = term_credits(report);
  double total = 0, won = 0;
  for (std::size_t i = 0; i < report.terms.size(); ++i) {
    total += report.terms[i].weight;
    won += report.terms[i].weight * credits[i];
  }
  return total > 0 ? report.max_score * won / total : 0.0;
}

std::string credit_text(const Report& report, const TermReport& term, double credit) {
  char earns[64];
  if (credit >= 0.005)
    std::snprintf(earns, sizeof earns, "earns %.2f of its weight", credit);
  else
    std::snprintf(earns, sizeof earns, "earns none of its weight");
  if (const char* why = unmeasured(report, term)) return std::string(earns) + ": " + why;
  double widest = 0;
  std::size_t wholly = 0;
  for (const SetupFigures& setup : term.setups)
    if (setup.wrong) {
      widest = std::max(widest, setup.share);
      if (setup.lost) ++wholly;
    }
  char text[200];
  std::snprintf(text, sizeof text, "%s: off on %s%.1f%% of its pixels in %zu of %zu setups", earns,
                term.setups_wrong > 1 ? "up to " : "", widest * 100, term.setups_wrong, term.setups_judged);
  std::string out = text;
  if (wholly > 0) out += ", wholly in " + std::to_string(wholly);
  return out;
}

}  // namespace grader::report
