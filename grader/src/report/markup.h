// Escaping for the markup the report writers produce (HTML, JUnit XML).
#pragma once

#include <string>

namespace grader::report {

// Text or an attribute value: & < > " ' escaped; control characters other than tab and line
// break become spaces (XML 1.0 allows none of them).
std::string escape_markup(const std::string& text);

// A path segment of a URL: every byte but A-Z a-z 0-9 - . _ ~ percent-encoded, so a folder
// named by a student ("<b>ob", "chloé martin") links correctly and injects nothing.
std::string url_segment(const std::string& text);

}  // namespace grader::report
