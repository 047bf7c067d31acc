// The class summary of `grader grade`: verdict counts, the score distribution and the most
// common findings ("31% did not clamp n.l"), as JSON and as CSV with a row per student.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace grader::report {

struct StudentRow {
  std::string student;
  std::string verdict;
  double score = 0;
  double max_score = 0;
  std::vector<std::string> wrong;
  std::vector<std::string> codes;
  bool has_html = true;  // <student>/report.html exists (the class index links to it, else to report.json)
};

nlohmann::json class_summary(const std::string& task, const std::vector<StudentRow>& rows);
std::string class_csv(const std::vector<StudentRow>& rows);

}  // namespace grader::report
