#include "report/term_tests.h"

#include <cmath>

#include "report/score.h"
#include "report/names.h"

namespace grader::report {

double hundredths(double value) { return std::round(value * 100) / 100; }

std::vector<TermTest> term_tests(const Report& report) {
  const std::vector<double> credits = term_credits(report);
  double total_weight = 0;
  for (const TermReport& term : report.terms)
    if (term.weight > 0) total_weight += term.weight;
  std::vector<TermTest> tests;
  for (std::size_t i = 0; i < report.terms.size(); ++i) {
    if (report.terms[i].weight <= 0) continue;
    TermTest t;
    t.term = &report.terms[i];
    t.credit = credits[i];
    t.earned = t.credit == 1;
    t.docked = !t.earned && t.term->status == TermStatus::ok && !named_by_error(report, t.term->term);
    for (const Finding& f : report.findings)
      if (f.term == t.term->term) t.findings.push_back(&f);
    tests.push_back(std::move(t));
  }
  double so_far = 0;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const double share = total_weight > 0 ? report.max_score * tests[i].term->weight / total_weight : 0;
    tests[i].max_points = i + 1 == tests.size() ? hundredths(report.max_score - so_far) : hundredths(share);
    so_far += tests[i].max_points;
    tests[i].points = hundredths(tests[i].max_points * tests[i].credit);
  }
  return tests;
}

std::string unexplained_loss(const Report& report, const TermTest& test) {
  if (test.docked)
    return "This term is right, but the whole picture is wrong in a way no single term explains (see the "
           "overall output); that costs this term's points.";
  if (!test.findings.empty() || test.term->status != TermStatus::untested) return "";
  for (const TermReport& term : report.terms)
    if (term.term == spec::Term::geometry && term.status == TermStatus::wrong)
      return "Not tested: the object does not land where it should on screen (geometry is wrong), so the "
             "lighting could not be compared; see the overall output.";
  return "Not tested: " + std::string(verdict_name(report.verdict)) + " (see the overall output).";
}

std::string credit_note(const Report& report, const TermTest& test) {
  if (report.score_rule.credit != spec::Credit::partial || test.term->status != TermStatus::wrong) return "";
  return "This term " + credit_text(report, *test.term, test.credit) + ".";
}

std::vector<const Finding*> general_findings(const Report& report, const std::vector<TermTest>& tests) {
  std::vector<const Finding*> out;
  for (const Finding& f : report.findings) {
    bool has_test = false;
    for (const TermTest& t : tests) has_test |= f.term == t.term->term;
    if (!has_test) out.push_back(&f);
  }
  return out;
}

}  // namespace grader::report
