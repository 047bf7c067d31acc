#include "report/gradescope.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string_view>

#include "report/json.h"
#include "report/names.h"
#include "report/term_tests.h"

namespace grader::report {
namespace {

// Text as Markdown shows it, inert: every mark that could format it, link, embed or make raw HTML
// (uKa * uLightAmbient, not_clamped, a folder named "[x](javascript:...)" or "<img ...>")
// escaped with a backslash, and a line break made a space, so no heading, list or rule starts
// inside it.
std::string markdown_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n' || c == '\r') {
      out += ' ';
      continue;
    }
    if (std::string_view("\\`*_[]<>#|~!=+-&").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

// A fenced block of code that `text` cannot close: a fence of backquotes longer than any run of
// them inside (CommonMark closes a fence only with one at least as long). The text is shown as
// it is, backquotes and markup included.
std::string code_block(const std::string& text) {
  std::size_t longest = 0, run = 0;
  for (char c : text) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  const std::string fence(std::max<std::size_t>(3, longest + 1), '`');
  return fence + "\n" + text + (text.empty() || text.back() == '\n' ? "" : "\n") + fence + "\n";
}

// A finding as a Markdown list item: what is wrong, then on its own line what to try.
void write_finding(std::ostringstream& out, const Finding& f) {
  out << "- " << markdown_text(f.message) << "\n";
  if (!f.hint.empty()) out << "  \n  Try: " << markdown_text(f.hint) << "\n";
}

}  // namespace

nlohmann::json gradescope_results(const Report& report) {
  nlohmann::json out;
  out["score"] = hundredths(report.score);
  out["execution_time"] = hundredths(report.seconds);
  out["visibility"] = "visible";
  out["stdout_visibility"] = "hidden";
  out["output_format"] = "md";
  // For disputes: which grader wrote it, and the command that grades the same files again.
  out["extra_data"] = {{"grader_version", GRADER_VERSION},
                       {"task_digest", report.task_digest},
                       {"reproduce", reproduce_command(report)}};
  // The scored terms, in the report's order (report/term_tests.h), so the tests add up to the score.
  const std::vector<TermTest> scored = term_tests(report);
  nlohmann::json tests = nlohmann::json::array();
  for (const TermTest& test : scored) {
    nlohmann::json t;
    t["name"] = spec::term_name(test.term->term);
    t["max_score"] = test.max_points;
    t["score"] = test.points;
    t["status"] = test.earned ? "passed" : "failed";
    std::ostringstream output;
    for (const Finding* f : test.findings) write_finding(output, *f);
    if (const std::string loss = unexplained_loss(report, test); !loss.empty()) output << loss << "\n";
    if (const std::string note = credit_note(report, test); !note.empty())
      output << markdown_text(note) << "\n";
    t["output"] = output.str();
    t["output_format"] = "md";
    // The codes of its findings, for filtering and statistics on Gradescope.
    nlohmann::json tags = nlohmann::json::array();
    for (const Finding* f : test.findings) tags.push_back(code_name(f->code));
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
    out["score"] = hundredths(sum);
  }
  // Compile errors, and findings that belong to no test (no term, or a term that scores nothing,
  // such as geometry), go in the overall output.
  std::ostringstream general;
  general << "**Verdict:** " << markdown_text(verdict_name(report.verdict)) << "\n\n";
  // The compiler's messages as they are, in a block of code that nothing in them can close (a
  // file's path holds folder names a student chose; a message may echo their code).
  if (!report.diagnostics.empty()) {
    std::string block;
    for (const Diagnostic& d : report.diagnostics)
      block += diagnostic_place(d, d.where.file) + ": " + severity_name(d.severity) + ": " + d.message + "\n";
    general << code_block(block) << "\n";
  }
  for (const Finding* f : general_findings(report, scored)) write_finding(general, *f);
  out["output"] = general.str();
  return with_valid_utf8(std::move(out));
}

}  // namespace grader::report
