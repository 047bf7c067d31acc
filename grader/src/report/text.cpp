#include "report/text.h"

#include <cstdio>
#include <sstream>
#include <vector>

#include "report/json.h"
#include "report/markup.h"
#include "report/score.h"

namespace grader::report {

std::string summary(const Report& report, bool colour, const std::map<std::string, std::string>& paths) {
  auto paint = [&](const char* code, const std::string& text) {
    return colour ? std::string("\033[") + code + "m" + text + "\033[0m" : text;
  };
  std::ostringstream out;
  for (const Diagnostic& d : report.diagnostics) {
    const auto shown = paths.find(d.where.file);
    const std::string place = diagnostic_place(d, d.where.file.empty()   ? std::string("<link>")
                                                  : shown != paths.end() ? shown->second
                                                                         : d.where.file);
    const std::string severity = severity_name(d.severity);
    // A file's path and a compiler's message may hold what a student wrote: shown inert.
    out << terminal_text(place) << ": " << paint(d.severity == Severity::error ? "31" : "33", severity) << ": "
        << terminal_text(d.message) << "\n";
  }
  const bool passed = report.verdict == Verdict::pass;
  char score[64];
  std::snprintf(score, sizeof score, "%.1f / %.0f", report.score, report.max_score);
  out << report.task << ": " << paint(passed ? "32;1" : "31;1", verdict_name(report.verdict)) << "  (score "
      << score << ")\n";
  const std::vector<double> credits = term_credits(report);
  for (std::size_t i = 0; i < report.terms.size(); ++i) {
    const TermReport& term = report.terms[i];
    const char* code = term.status == TermStatus::ok ? "32" : term.status == TermStatus::wrong ? "31" : "33";
    const std::string name = spec::term_name(term.term);
    out << "  " << name << std::string(name.size() < 10 ? 10 - name.size() : 1, ' ')
        << paint(code, term_status_name(term.status));
    // Under partial credit, what a wrong term still earns, and why.
    if (report.score_rule.credit == spec::Credit::partial && term.status == TermStatus::wrong &&
        term.weight > 0)
      out << "  (" << credit_text(report, term, credits[i]) << ")";
    out << "\n";
  }
  // A mistake that makes several terms wrong has a finding per term with the same words:
  // print them once, with every term's pixel under it.
  std::vector<bool> shown(report.findings.size(), false);
  auto pixel_line = [](const Finding& f) {
    char where[200];
    std::snprintf(where, sizeof where,
                  "      %s%sat pixel (%d, %d): expected (%.3f, %.3f, %.3f), yours (%.3f, %.3f, %.3f)\n",
                  f.term ? spec::term_name(*f.term) : "", f.term ? " " : "", (*f.pixel)[0], (*f.pixel)[1],
                  (*f.expected)[0], (*f.expected)[1], (*f.expected)[2], (*f.actual)[0], (*f.actual)[1],
                  (*f.actual)[2]);
    return std::string(where);
  };
  for (std::size_t i = 0; i < report.findings.size(); ++i) {
    if (shown[i]) continue;
    const Finding& f = report.findings[i];
    const char* code = f.severity == Severity::error ? "31" : f.severity == Severity::warning ? "33" : "36";
    out << "  " << paint(code, std::string("- ") + severity_name(f.severity)) << " [" << code_name(f.code)
        << "] " << terminal_text(f.message) << "\n";
    for (std::size_t j = i; j < report.findings.size(); ++j) {
      const Finding& same = report.findings[j];
      if (j != i && (same.code != f.code || same.message != f.message)) continue;
      shown[j] = true;
      if (same.pixel && same.expected && same.actual) out << pixel_line(same);
    }
    if (!f.hint.empty()) out << "      try: " << terminal_text(f.hint) << "\n";
  }
  return valid_utf8(out.str());  // a compiler's message may quote one byte of a character
}

}  // namespace grader::report
