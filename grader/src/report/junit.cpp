#include "report/junit.h"

#include <cstdio>
#include <map>
#include <sstream>

#include "report/markup.h"

namespace grader::report {
namespace {

std::string seconds(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", value);
  return text;
}

}  // namespace

std::string junit_xml(const std::vector<JUnitCase>& cases) {
  std::map<std::string, std::vector<const JUnitCase*>> suites;
  for (const JUnitCase& c : cases) suites[c.suite].push_back(&c);
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n";
  for (const auto& [suite, members] : suites) {
    std::size_t failures = 0;
    double total = 0;
    for (const JUnitCase* c : members) {
      failures += c->failure.empty() ? 0 : 1;
      total += c->seconds;
    }
    out << "  <testsuite name=\"" << escape_markup(suite) << "\" tests=\"" << members.size()
        << "\" failures=\"" << failures << "\" time=\"" << seconds(total) << "\">\n";
    for (const JUnitCase* c : members) {
      out << "    <testcase classname=\"" << escape_markup(suite) << "\" name=\"" << escape_markup(c->name)
          << "\" time=\"" << seconds(c->seconds) << "\"";
      if (c->failure.empty()) {
        out << "/>\n";
      } else {
        out << ">\n      <failure message=\"" << escape_markup(c->failure) << "\"/>\n    </testcase>\n";
      }
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
  return out.str();
}

}  // namespace grader::report
