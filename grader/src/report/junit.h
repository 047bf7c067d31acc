// JUnit XML, the format CI systems read: one <testsuite> per suite, one <testcase> each.
#pragma once

#include <string>
#include <vector>

namespace grader::report {

// A test case: passed, failed (the submission or check is wrong) or in error (it could not be
// judged: a crash, a time limit). junit_xml writes the failure's one line as the message and
// `details` as the element's text, where CI systems (GitLab) show it.
struct JUnitCase {
  std::string suite;  // e.g. the task
  std::string name;
  std::string failure;  // empty: passed; else one line
  bool error = false;   // a <error>, not a <failure>
  std::string type;     // the failure's kind, e.g. the verdict
  std::string details;  // several lines: what is wrong and what to try
  double seconds = 0;
};

std::string junit_xml(const std::vector<JUnitCase>& cases);

}  // namespace grader::report
