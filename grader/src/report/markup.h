// Escaping for the markup the report writers produce (HTML, JUnit XML).
#pragma once

#include <string>
#include <string_view>

namespace grader::report {

// `text` as valid UTF-8: each byte that does not belong to a well-formed UTF-8 sequence (a
// Latin-1 letter, half of a character that glslang quoted, a folder name in another encoding)
// becomes U+FFFD, the replacement character; everything else is kept as it is. Every writer
// passes what it did not write itself through this, so no output is ever invalid UTF-8.
std::string valid_utf8(std::string_view text);

// The length of the well-formed UTF-8 sequence at `text[at]` (1 to 4), or 0 when there is none
// there (strict, as RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF).
std::size_t utf8_sequence_length(std::string_view text, std::size_t at);

// Text or an attribute value, made valid UTF-8: & < > " ' escaped; control characters other
// than tab and line break (DEL too) become spaces, and U+FFFE, U+FFFF and the C1 controls become U+FFFD
// (XML 1.0 allows none of the first: one makes a whole junit.xml unreadable).
std::string escape_markup(const std::string& text);

// Valid UTF-8 `text` with each C1 control (U+0080 to U+009F, which some terminals obey and XML
// discourages) made U+FFFD.
std::string without_c1(const std::string& text);

// Text for a terminal, made valid UTF-8, with every control character made visible and inert:
// C0 controls and DEL as ^X (ESC as ^[, so no escape sequence reaches the terminal), C1 controls
// (U+0080 to U+009F, which some terminals obey) as \u0080 ... A tab and a line break stay.
std::string terminal_text(const std::string& text);

// A CSV cell's text, neutralised as OWASP advises against formula injection: a cell that starts
// with = + - @, a tab or a carriage return gets a leading ', and every control character (C0,
// DEL, C1) becomes U+FFFD (a cell stays one line). Quoting (RFC 4180) is the writer's.
std::string csv_text(const std::string& text);

// A path segment of a URL: every byte but A-Z a-z 0-9 - . _ ~ percent-encoded, so a folder
// named by a student ("<b>ob", "chloé martin") links correctly and injects nothing.
std::string url_segment(const std::string& text);

// `bytes` in base64 (RFC 4648, with padding), for data URIs and data held in a page.
std::string base64(std::string_view bytes);

// "data:image/png;base64,...": a PNG file's bytes as a URI (an HTML page's or a JSON's picture).
std::string png_data_uri(std::string_view png);

}  // namespace grader::report
