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

// Text inside an element: markup escaped; the one sequence CDATA cannot hold is not needed.
std::string junit_xml(const std::vector<JUnitCase>& cases) {
  std::map<std::string, std::vector<const JUnitCase*>> suites;
  for (const JUnitCase& c : cases) suites[c.suite].push_back(&c);
  std::size_t all_failures = 0, all_errors = 0;
  double all_time = 0;
  for (const JUnitCase& c : cases) {
    if (!c.failure.empty()) ++(c.error ? all_errors : all_failures);
    all_time += c.seconds;
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"" << cases.size()
      << "\" failures=\"" << all_failures << "\" errors=\"" << all_errors << "\" time=\"" << seconds(all_time)
      << "\">\n";
  for (const auto& [suite, members] : suites) {
    std::size_t failures = 0, errors = 0;
    double total = 0;
    for (const JUnitCase* c : members) {
      if (!c->failure.empty()) ++(c->error ? errors : failures);
      total += c->seconds;
    }
    out << "  <testsuite name=\"" << escape_markup(suite) << "\" tests=\"" << members.size()
        << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" time=\"" << seconds(total)
        << "\">\n";
    for (const JUnitCase* c : members) {
      out << "    <testcase classname=\"" << escape_markup(suite) << "\" name=\"" << escape_markup(c->name)
          << "\" time=\"" << seconds(c->seconds) << "\"";
      if (c->failure.empty()) {
        out << "/>\n";
        continue;
      }
      const char* element = c->error ? "error" : "failure";
      out << ">\n      <" << element << " message=\"" << escape_markup(c->failure) << "\"";
      if (!c->type.empty()) out << " type=\"" << escape_markup(c->type) << "\"";
      out << ">" << escape_markup(c->details.empty() ? c->failure : c->details) << "</" << element
          << ">\n    </testcase>\n";
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
  return out.str();
}

}  // namespace grader::report
