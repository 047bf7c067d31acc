#include "report/score.h"

#include <algorithm>

namespace grader::report {

bool named_by_error(const Report& report, std::optional<spec::Term> term) {
  return std::any_of(report.findings.begin(), report.findings.end(),
                     [&](const Finding& f) { return f.severity == Severity::error && f.term == term; });
}

std::vector<bool> earned_terms(const Report& report) {
  std::vector<bool> earned;
  for (const TermReport& term : report.terms)
    earned.push_back(term.status == TermStatus::ok && !named_by_error(report, term.term));
  const bool unblamed = named_by_error(report, std::nullopt);
  const bool all_earned = std::all_of(earned.begin(), earned.end(), [](bool e) { return e; });
  if (unblamed && all_earned) {
    std::size_t docked = report.terms.size();
    for (std::size_t i = 0; i < report.terms.size(); ++i)
      if (report.terms[i].weight > 0 &&
          (docked == report.terms.size() || report.terms[i].weight < report.terms[docked].weight))
        docked = i;
    if (docked < earned.size()) earned[docked] = false;
  }
  return earned;
}

double score_of(const Report& report) {
  const std::vector<bool> earned = earned_terms(report);
  double total = 0, won = 0;
  for (std::size_t i = 0; i < report.terms.size(); ++i) {
    total += report.terms[i].weight;
    if (earned[i]) won += report.terms[i].weight;
  }
  return total > 0 ? report.max_score * won / total : 0.0;
}

}  // namespace grader::report
