#include "report/gradescope.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string_view>

#include "core/score.h"
#include "report/json.h"
#include "report/names.h"

namespace grader::report {
namespace {

double rounded(double value) { return std::round(value * 100) / 100; }

// Text as Markdown shows it: the marks that would format it (uKa * uLightAmbient, not_clamped)
// escaped.
std::string markdown_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::string_view("\\`*_[]<>#|~").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

// A finding as a Markdown list item: what is wrong, then on its own line what to try.
void write_finding(std::ostringstream& out, const Finding& f) {
  out << "- " << markdown_text(f.message) << "\n";
  if (!f.hint.empty()) out << "  \n  Try: " << markdown_text(f.hint) << "\n";
}

// What a student reads under a test: the findings on that term, each with its hint.
std::string term_output(const Report& report, spec::Term term) {
  std::ostringstream out;
  for (const Finding& f : report.findings)
    if (f.term == term) write_finding(out, f);
  return out.str();
}

}  // namespace

nlohmann::json gradescope_results(const Report& report) {
  nlohmann::json out;
  out["score"] = rounded(report.score);
  out["execution_time"] = rounded(report.seconds);
  out["visibility"] = "visible";
  out["stdout_visibility"] = "hidden";
  out["output_format"] = "md";
  // For disputes: which grader wrote it, and the command that grades the same files again.
  out["extra_data"] = {{"grader_version", GRADER_VERSION}, {"reproduce", reproduce_command(report)}};
  // The scored terms, in the report's order, each earning its share by the rule of the
  // grader's own score (core/score.h), so the tests add up to the score.
  const std::vector<bool> earned_by_term = earned_terms(report);
  double total_weight = 0;
  std::vector<const TermReport*> scored;
  std::vector<bool> earned;
  for (std::size_t i = 0; i < report.terms.size(); ++i)
    if (report.terms[i].weight > 0) {  // a gate like geometry scores through the other terms
      scored.push_back(&report.terms[i]);
      earned.push_back(earned_by_term[i]);
      total_weight += report.terms[i].weight;
    }
  // The test that pays for an error no term is blamed for: ok, named by no error, yet not earned.
  auto docked = [&](std::size_t i) {
    return !earned[i] && scored[i]->status == TermStatus::ok && !named_by_error(report, scored[i]->term);
  };

  bool geometry_wrong = false;
  for (const TermReport& term : report.terms)
    geometry_wrong |= term.term == spec::Term::geometry && term.status == TermStatus::wrong;
  nlohmann::json tests = nlohmann::json::array();
  double max_so_far = 0;
  for (std::size_t i = 0; i < scored.size(); ++i) {
    const TermReport& term = *scored[i];
    // Each test's share, rounded to hundredths; the last takes what rounding left, so the tests'
    // max_score add up to the submission's exactly.
    const double share = total_weight > 0 ? report.max_score * term.weight / total_weight : 0;
    const double max_score = i + 1 == scored.size() ? rounded(report.max_score - max_so_far) : rounded(share);
    max_so_far += max_score;
    nlohmann::json t;
    t["name"] = spec::term_name(term.term);
    t["max_score"] = max_score;
    t["score"] = earned[i] ? max_score : 0.0;
    t["status"] = earned[i] ? "passed" : "failed";
    std::string output = term_output(report, term.term);
    if (docked(i))
      output +=
          "This term is right, but the whole picture is wrong in a way no single term explains (see the "
          "overall output); that costs this term's points.\n";
    if (output.empty() && term.status == TermStatus::untested)
      output = geometry_wrong ? "Not tested: the object does not land where it should on screen (geometry is "
                                "wrong), so the lighting could not be compared; see the overall output."
                              : "Not tested: " + std::string(verdict_name(report.verdict)) +
                                    " (see the overall output).";
    t["output"] = output;
    t["output_format"] = "md";
    // The codes of its findings, for filtering and statistics on Gradescope.
    nlohmann::json tags = nlohmann::json::array();
    for (const Finding& f : report.findings)
      if (f.term == term.term) tags.push_back(code_name(f.code));
    t["tags"] = tags;
    t["visibility"] = "visible";
    tests.push_back(t);
  }
  out["tests"] = tests;
  // The tests' scores are the score, so that Gradescope's total and the tests agree to the cent
  // (the grader's own score differs from their sum by a rounding at most).
  if (!scored.empty()) {
    double sum = 0;
    for (const nlohmann::json& t : tests) sum += t["score"].get<double>();
    out["score"] = rounded(sum);
  }
  // Compile errors, and findings that belong to no test (no term, or a term that scores nothing,
  // such as geometry), go in the overall output.
  std::ostringstream general;
  general << "**Verdict:** " << markdown_text(verdict_name(report.verdict)) << "\n\n";
  // The compiler's messages as they are, in a block of code (a backquote in one would end it).
  if (!report.diagnostics.empty()) {
    general << "```\n";
    for (const Diagnostic& d : report.diagnostics) {
      general << d.where.file;
      if (d.where.line > 0) general << ":" << d.where.line;
      if (d.where.line > 0 && d.where.column > 0) general << ":" << d.where.column;
      std::string message = d.message;
      std::replace(message.begin(), message.end(), '`', '\'');
      general << ": " << severity_name(d.severity) << ": " << message << "\n";
    }
    general << "```\n\n";
  }
  for (const Finding& f : report.findings) {
    bool has_test = false;
    for (const TermReport* term : scored) has_test |= f.term == term->term;
    if (!has_test) write_finding(general, f);
  }
  out["output"] = general.str();
  return with_valid_utf8(std::move(out));
}

}  // namespace grader::report
