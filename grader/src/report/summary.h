// The class summary of `grader grade`: verdict counts, the score distribution and the most
// common findings ("31% did not clamp n.l"), as JSON and as CSV with a row per student.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grader/finding.h"
#include "grader/grader.h"

namespace grader::report {

struct StudentRow {
  std::string student;
  Verdict verdict = Verdict::crash;
  double score = 0;
  double max_score = 0;
  std::vector<spec::Term> wrong;
  std::vector<FindingCode> codes;
  bool has_html = true;  // <student>/report.html exists (the class index links to it, else to report.json)
  // For a submission that was not judged (it did not compile, link or run): its first error
  // message with its place, "fragment.glsl:12:5: 'normalise' : no matching overloaded
  // function found" (the class index shows it); empty otherwise.
  std::string problem;
};

// What the class summary and the class index say of a class, before either spells it.
struct ClassFigures {
  std::size_t students = 0;
  std::map<std::string, std::size_t> verdicts;  // by verdict_name: the JSON's order
  double max_score = 0;
  std::optional<double> mean, median, min, max;  // none for an empty class
  std::vector<std::size_t> histogram;           // ten buckets over [0, max_score]
  // The most common findings, most students first: a student counts once per code.
  struct Common {
    FindingCode code;
    std::size_t students = 0;
    double share = 0;  // of the class, to 4 decimals
  };
  std::vector<Common> common;
};
ClassFigures class_figures(const std::vector<StudentRow>& rows);

// A row's wrong terms and codes as the CSV and the class index list them.
std::string spelled_terms(const std::vector<spec::Term>& terms, const char* separator);
std::string spelled_codes(const std::vector<FindingCode>& codes);

nlohmann::json class_summary(const std::string& task, const std::vector<StudentRow>& rows);
std::string class_csv(const std::vector<StudentRow>& rows);

}  // namespace grader::report
