#include "checks/samples.h"

#include <algorithm>
#include <filesystem>

#include <toml++/toml.h>

#include "core/install_paths.h"
#include "report/names.h"
#include "spec/task.h"

namespace grader::runner {

namespace fs = std::filesystem;

Result<std::vector<Sample>> find_samples(const std::string& root) {
  std::vector<Sample> out;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return fail({root, 0, 0}, "the samples folder does not exist");
  for (const auto& task_dir : fs::directory_iterator(root, ec)) {
    if (std::error_code dir_ec; !task_dir.is_directory(dir_ec)) continue;
    for (const auto& sample_dir : fs::directory_iterator(task_dir.path(), ec)) {
      const fs::path expect = sample_dir.path() / "expect.toml";
      if (!fs::exists(expect, ec)) continue;
      Sample sample;
      sample.task = task_dir.path().filename().string();
      sample.name = sample_dir.path().filename().string();
      sample.folder = sample_dir.path().string();
      Result<std::string> text = spec::read_toml_file(expect.string(), "expectation file");
      if (!text) return std::unexpected(text.error());
      try {
        toml::table table = toml::parse(*text, expect.string());
        auto where = [&](const toml::node* node) {
          const auto& begin = node ? node->source().begin : table.source().begin;
          return SourceLoc{expect.string(), static_cast<int>(begin.line), static_cast<int>(begin.column)};
        };
        const toml::node* verdict = table.get("verdict");
        if (verdict == nullptr || !verdict->is_string())
          return fail(where(verdict), "expect.toml needs verdict = \"pass\" (or fail, compile_error, ...)");
        const std::string verdict_text = *verdict->value<std::string>();
        const std::optional<Verdict> expected = report::parse_verdict(verdict_text);
        if (!expected) {
          std::string message = "'";
          message += verdict_text;
          message += "' is not a verdict (one of ";
          message += report::verdict_names();
          message += ")";
          return fail(where(verdict), message);
        }
        sample.verdict = *expected;
        sample.description = table["description"].value_or(std::string());
        if (const toml::node* wrong = table.get("wrong")) {
          const toml::array* list = wrong->as_array();
          if (list == nullptr) return fail(where(wrong), "wrong must be a list of term names");
          for (const toml::node& term : *list) {
            if (!term.is_string()) return fail(where(&term), "wrong must be a list of term names");
            const std::string name = *term.value<std::string>();
            const std::optional<spec::Term> known = spec::parse_term(name);
            if (!known) {
              // Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on "'" + std::string.
              std::string message = "'";
              message += name;
              message += "' is not a term (ambient, diffuse, specular, emission or geometry)";
              return fail(where(&term), message);
            }
            sample.wrong.insert(*known);
          }
        }
        if (const toml::node* codes = table.get("codes")) {
          const toml::array* list = codes->as_array();
          if (list == nullptr) return fail(where(codes), "codes must be a list of finding codes");
          sample.codes.emplace();
          for (const toml::node& code : *list) {
            if (!code.is_string()) return fail(where(&code), "codes must be a list of finding codes");
            sample.codes->insert(*code.value<std::string>());
          }
        }
        for (const auto& [key, value] : table)
          if (key != "description" && key != "verdict" && key != "wrong" && key != "codes")
            return fail(where(&value), "expect.toml has no key '" + std::string(key.str()) +
                                           "' (it knows description, verdict, wrong and codes)");
      } catch (const toml::parse_error& error) {
        return fail({expect.string(), static_cast<int>(error.source().begin.line),
                     static_cast<int>(error.source().begin.column)},
                    "this is not valid TOML: " + std::string(error.description()));
      }
      out.push_back(std::move(sample));
    }
  }
  std::sort(out.begin(), out.end(), [](const Sample& a, const Sample& b) {
    return a.task != b.task ? a.task < b.task : a.name < b.name;
  });
  return out;
}

std::set<spec::Term> wrong_terms(const Report& report) {
  std::set<spec::Term> wrong;
  for (const TermReport& term : report.terms)
    if (term.status == TermStatus::wrong) wrong.insert(term.term);
  return wrong;
}

SampleOutcome compare_with_expectation(const Sample& sample, const Report& report) {
  SampleOutcome outcome;
  outcome.got_verdict = report.verdict;
  outcome.got_wrong = wrong_terms(report);
  for (const Finding& f : report.findings)
    if (f.severity == Severity::error) outcome.got_codes.insert(report::code_name(f.code));
  outcome.matches = outcome.got_verdict == sample.verdict && outcome.got_wrong == sample.wrong &&
                    (!sample.codes || *sample.codes == outcome.got_codes);
  return outcome;
}

std::string default_samples_root() {
  std::error_code ec;
  if (fs::is_directory("submissions", ec)) return "submissions";
  return (data_dir() / "submissions").string();
}

}  // namespace grader::runner
