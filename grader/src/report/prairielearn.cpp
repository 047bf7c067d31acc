#include "report/prairielearn.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report/images.h"
#include "report/json.h"
#include "report/markup.h"
#include "report/names.h"
#include "report/term_tests.h"

namespace grader::report {
namespace {

// A finding as plain text (PrairieLearn shows a message as it is): what is wrong, then what to try.
void write_finding(std::ostringstream& out, const Finding& f) {
  out << f.message << "\n";
  if (!f.hint.empty()) out << "Try: " << f.hint << "\n";
}

// Where it was seen, for the test's output: the setup and the pixel, expected and yours.
void write_where(std::ostringstream& out, const Finding& f) {
  if (f.scene.scene.empty()) return;
  out << "scene " << f.scene.scene << " under light " << f.scene.light;
  if (f.pixel && f.expected && f.actual) {
    char text[160];
    std::snprintf(text, sizeof text,
                  ", pixel (%d, %d): expected (%.3f, %.3f, %.3f), yours (%.3f, %.3f, %.3f)", (*f.pixel)[0],
                  (*f.pixel)[1], (*f.expected)[0], (*f.expected)[1], (*f.expected)[2], (*f.actual)[0],
                  (*f.actual)[1], (*f.actual)[2]);
    out << text;
  }
  out << "\n";
}

std::string diagnostic_text(const Diagnostic& d) {
  return diagnostic_place(d, d.where.file.empty() ? std::string("<link>") : d.where.file) + ": " +
         severity_name(d.severity) + ": " + d.message;
}

}  // namespace

bool prairielearn_gradable(Verdict verdict) {
  return verdict != Verdict::missing_file && verdict != Verdict::compile_error && verdict != Verdict::link_error &&
         verdict != Verdict::interface_error;
}

nlohmann::json prairielearn_results(const Report& report, const std::vector<Picture>& pictures) {
  nlohmann::json out;
  const bool gradable = prairielearn_gradable(report.verdict);
  out["gradable"] = gradable;
  std::ostringstream general;  // what belongs to no test: the compiler's words, general findings
  for (const Diagnostic& d : report.diagnostics) general << diagnostic_text(d) << "\n";
  if (!gradable) {
    // What to mend before it can be graded; the attempt does not count.
    nlohmann::json errors = nlohmann::json::array();
    for (const Diagnostic& d : report.diagnostics)
      if (d.severity == Severity::error) errors.push_back(diagnostic_text(d));
    for (const Finding& f : report.findings)
      if (f.severity == Severity::error)
        errors.push_back(f.hint.empty() ? f.message : f.message + " Try: " + f.hint);
    if (errors.empty())
      errors.push_back(std::string("The shaders could not be graded: ") + verdict_name(report.verdict));
    out["format_errors"] = errors;
    out["message"] = std::string("Not graded (") + verdict_name(report.verdict) +
                     "): mend what is listed and submit again; this attempt does not count.";
    out["output"] = general.str();
  } else {
    const std::vector<TermTest> scored = term_tests(report);
    nlohmann::json tests = nlohmann::json::array();
    double points = 0;
    for (const TermTest& test : scored) {
      std::ostringstream message, output;
      for (const Finding* f : test.findings) {
        write_finding(message, *f);
        write_where(output, *f);
      }
      if (const std::string loss = unexplained_loss(report, test); !loss.empty()) message << loss << "\n";
      if (const std::string note = credit_note(report, test); !note.empty()) message << note << "\n";
      if (message.str().empty()) message << "Right on every scene and light.\n";
      const std::string name = spec::term_name(test.term->term);
      tests.push_back({{"name", name},
                       {"description", "The " + name + " term, judged on every scene and light of the task"},
                       {"points", test.points},
                       {"max_points", test.max_points},
                       {"message", message.str()},
                       {"output", output.str()}});
      points += test.points;
    }
    out["tests"] = tests;
    // The tests' points over the task's, so the score and the tests agree; with no scored term,
    // the grader's own.
    out["score"] = !scored.empty() && report.max_score > 0 ? points / report.max_score
                   : report.max_score > 0                  ? report.score / report.max_score
                                                           : (report.verdict == Verdict::pass ? 1.0 : 0.0);
    char score[64];
    std::snprintf(score, sizeof score, "%.1f of %.0f", scored.empty() ? report.score : points,
                  report.max_score);
    out["message"] = std::string("Verdict: ") + verdict_name(report.verdict) + "; score " + score + ".";
    for (const Finding* f : general_findings(report, scored)) write_finding(general, *f);
    out["output"] = general.str();
  }
  // For disputes: which grader wrote it, and the command that grades the same files again.
  out["grader_version"] = GRADER_VERSION;
  out["reproduce"] = reproduce_command(report);
  out["task_digest"] = report.task_digest;
  out = with_valid_utf8(std::move(out));
  // Pictures while the file stays under the limit, the first ones first.
  nlohmann::json images = nlohmann::json::array();
  std::size_t size = out.dump().size();
  for (const Picture& p : pictures) {
    nlohmann::json image = {{"label", p.label}, {"url", png_data_uri(p.png)}};
    const std::size_t more = image.dump().size() + 1;
    if (size + more + 16 > kPrairieLearnResultsLimit) break;
    size += more;
    images.push_back(std::move(image));
  }
  if (!images.empty()) out["images"] = images;
  return out;
}

std::vector<Picture> prairielearn_pictures(const Report& report, const std::string& images_dir) {
  namespace fs = std::filesystem;
  std::vector<Picture> out;
  if (images_dir.empty()) return out;
  for (const Finding& f : report.findings) {
    if (f.severity != Severity::error || f.scene.scene.empty()) continue;
    std::string pass = f.term ? spec::term_name(*f.term) : "full";
    if (std::find(report.imaged_passes.begin(), report.imaged_passes.end(), std::pair{f.scene, pass}) ==
        report.imaged_passes.end())
      pass = "full";
    const std::string where = "scene " + f.scene.scene + " under light " + f.scene.light +
                              (pass == "full" ? std::string() : ", the " + pass + " term alone");
    const std::pair<const char*, std::string> kinds[] = {
        {"difference", "Where yours differs (orange: brighter, blue: darker), " + where},
        {"submission", "Yours, " + where},
        {"reference", "Expected, " + where}};
    for (const auto& [kind, label] : kinds) {
      std::ifstream in(fs::path(images_dir) / image_path(f.scene, pass, kind), std::ios::binary);
      if (!in) continue;
      std::ostringstream bytes;
      bytes << in.rdbuf();
      out.push_back({label, bytes.str()});
    }
    break;
  }
  return out;
}

}  // namespace grader::report
