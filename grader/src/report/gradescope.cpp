#include "report/gradescope.h"

#include <cmath>
#include <sstream>

namespace grader::report {
namespace {

double rounded(double value) { return std::round(value * 100) / 100; }

// What a student reads under a test: the findings on that term, each with its hint.
std::string term_output(const Report& report, const std::string& term) {
  std::ostringstream out;
  for (const Finding& f : report.findings) {
    if (f.term != term) continue;
    out << f.message << "\n";
    if (!f.hint.empty()) out << "Try: " << f.hint << "\n";
  }
  return out.str();
}

}  // namespace

nlohmann::json gradescope_results(const Report& report) {
  nlohmann::json out;
  out["score"] = rounded(report.score);
  out["execution_time"] = rounded(report.seconds);
  out["visibility"] = "visible";
  out["stdout_visibility"] = "hidden";
  double total_weight = 0;
  for (const TermReport& term : report.terms) total_weight += term.weight;
  nlohmann::json tests = nlohmann::json::array();
  for (const TermReport& term : report.terms) {
    if (term.weight <= 0) continue;  // a gate like geometry scores through the other terms
    const double max_score = total_weight > 0 ? report.max_score * term.weight / total_weight : 0;
    nlohmann::json t;
    t["name"] = term.name;
    t["max_score"] = rounded(max_score);
    t["score"] = term.status == "ok" ? rounded(max_score) : 0.0;
    t["status"] = term.status == "ok" ? "passed" : "failed";
    std::string output = term_output(report, term.name);
    if (output.empty() && term.status == "untested")
      output = "Not tested: " + std::string(verdict_name(report.verdict)) + " (see the overall output).";
    t["output"] = output;
    t["visibility"] = "visible";
    tests.push_back(t);
  }
  out["tests"] = tests;
  // Compile errors and findings that belong to no term go in the overall output.
  std::ostringstream general;
  general << "Verdict: " << verdict_name(report.verdict) << "\n";
  for (const Diagnostic& d : report.diagnostics) {
    general << d.file;
    if (d.line > 0) general << ":" << d.line;
    if (d.line > 0 && d.column > 0) general << ":" << d.column;
    general << ": " << severity_name(d.severity) << ": " << d.message << "\n";
  }
  for (const Finding& f : report.findings) {
    if (!f.term.empty()) continue;
    general << f.message << "\n";
    if (!f.hint.empty()) general << "Try: " << f.hint << "\n";
  }
  out["output"] = general.str();
  return out;
}

}  // namespace grader::report
