#include "report/junit.h"

#include <cstdio>
#include <map>
#include <sstream>

namespace grader::report {
namespace {

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t')
          out += ' ';
        else
          out += c;
    }
  }
  return out;
}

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
    out << "  <testsuite name=\"" << escape(suite) << "\" tests=\"" << members.size() << "\" failures=\""
        << failures << "\" time=\"" << seconds(total) << "\">\n";
    for (const JUnitCase* c : members) {
      out << "    <testcase classname=\"" << escape(suite) << "\" name=\"" << escape(c->name) << "\" time=\""
          << seconds(c->seconds) << "\"";
      if (c->failure.empty()) {
        out << "/>\n";
      } else {
        out << ">\n      <failure message=\"" << escape(c->failure) << "\"/>\n    </testcase>\n";
      }
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
  return out.str();
}

}  // namespace grader::report
