// JUnit XML, the format CI systems read: one <testsuite> per suite, one <testcase> each.
#pragma once

#include <string>
#include <vector>

namespace grader::report {

struct JUnitCase {
  std::string suite;  // e.g. the task
  std::string name;
  std::string failure;  // empty: passed
  double seconds = 0;
};

std::string junit_xml(const std::vector<JUnitCase>& cases);

}  // namespace grader::report
