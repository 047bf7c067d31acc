// Random hostile text in everything a student controls (folder and file names, compiler messages
// that echo their code, findings that quote them) through every output format: JSON stays valid,
// HTML escaped, Markdown inert, CSV cells neutralised, JUnit valid against the schema, the terminal
// free of escape sequences. Seeded, so a failure is the same on every run; each case is printed.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#ifdef GRADER_HAVE_CMARK
#include <cmark.h>
#endif

#include "report/gradescope.h"
#include "report/html.h"
#include "report/json.h"
#include "report/junit.h"
#include "report/markup.h"
#include "report/prairielearn.h"
#include "report/summary.h"
#include "report/text.h"

namespace grader::report {
namespace {

// Pieces of the text a hostile class writes: control and escape bytes, bytes that are not UTF-8,
// non-characters, quotes and backquotes, markup, links, images, formula starts, line breaks.
const std::vector<std::string> kPieces = {
    "\x01", "\x07", "\x08", "\x1b", "\x1b[31m", "\x1b]0;x\x07", "\x7f", "\xc2\x9b", "\xff", "\xc3", "\xed\xa0\x80",
    "\xef\xbf\xbe", "\xef\xbf\xbf", "'", "\"", "`", "```", "````", "<img src=x onerror=alert(1)>", "<script>",
    "](javascript:alert(1))", "![i](https:evil)", "[click]", "# Heading", "\n# H\n", "*", "_", "=", "+", "-",
    "@", "\t", "\r", "\n", ",", "\xc3\xa9", "\xf0\x9f\x99\x82", "&amp;", "]]>", "a", "phong_frag.glsl", " "};

std::string hostile(std::mt19937& random) {
  std::uniform_int_distribution<std::size_t> count(1, 8), piece(0, kPieces.size() - 1);
  std::string out;
  for (std::size_t n = count(random); n > 0; --n) out += kPieces[piece(random)];
  return out;
}

// The bytes of `s`, escaped, for the failure messages.
std::string shown(std::string_view s) {
  std::string out;
  for (char c : s) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      char code[8];
      std::snprintf(code, sizeof code, "\\x%02x", byte);
      out += code;
    }
  }
  return out;
}

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

Report report_with(const std::string& text) {
  Report r;
  r.task = "phong";
  r.submission = "class/" + text;
  r.verdict = Verdict::compile_error;
  r.max_score = 10;
  Diagnostic d;
  d.stage = "fragment";
  d.where = {text + "/phong_frag.glsl", 3, 7};
  d.message = "'" + text + "' : undeclared identifier";
  r.diagnostics.push_back(d);
  Finding f;
  f.severity = Severity::warning;
  f.code = Rule::interface_unknown_uniform;
  f.message = "The uniform '" + text + "' is not one the grader sets.";
  f.hint = "Did you mean '" + text + "'?";
  r.findings.push_back(f);
  r.sources.push_back({text + "/phong_frag.glsl", "void main() {} // " + text});
  return r;
}

// Outside the fenced blocks of a Markdown text, every mark that could start a heading, a link, an
// image or a tag is escaped; a fence is closed only by the same fence.
void expect_inert_markdown(const std::string& markdown, const std::string& text) {
  std::string outside;
  std::string fence;  // the open fence, if any
  std::size_t start = 0;
  while (start < markdown.size()) {
    const std::size_t end = markdown.find('\n', start);
    const std::string line = markdown.substr(start, end == std::string::npos ? std::string::npos : end - start);
    start = end == std::string::npos ? markdown.size() : end + 1;
    const bool fence_line = !line.empty() && line.find_first_not_of('`') == std::string::npos && line.size() >= 3;
    if (fence.empty()) {
      if (fence_line) fence = line;
      else outside += line + "\n";
    } else if (line == fence) {
      fence.clear();
    } else {
      // Inside a block, no line may close it early.
      EXPECT_FALSE(fence_line && line.size() >= fence.size()) << "closes the block: " << shown(text);
    }
  }
  EXPECT_TRUE(fence.empty()) << "a block left open: " << shown(text);
  for (std::size_t i = 0; i < outside.size(); ++i) {
    if (std::string_view("[]<>!#`").find(outside[i]) == std::string_view::npos) continue;
    EXPECT_TRUE(i > 0 && outside[i - 1] == '\\') << "unescaped " << outside[i] << " for " << shown(text);
  }
}

TEST(HostileOutputs, RandomHostileTextStaysInertInEveryOutputFormat) {
  std::mt19937 random(20261224);
  const std::filesystem::path xml = ::testing::TempDir() + "hostile-" + std::to_string(::getpid()) + ".xml";
  const std::string schema = std::string(GRADER_SOURCE_DIR) + "/tests/data/junit/junit-jenkins.xsd";
  const bool xmllint = std::system("command -v xmllint > /dev/null 2>&1") == 0;
  std::vector<JUnitCase> cases;
  std::vector<StudentRow> rows;
  const std::string plain_html = submission_html(report_with("alice"));
  for (int round = 0; round < 300; ++round) {
    const std::string text = hostile(random);
    SCOPED_TRACE(shown(text));
    const Report r = report_with(text);
    // JSON: written, valid UTF-8, read back.
    for (const nlohmann::json& document : {to_json(r), gradescope_results(r), prairielearn_results(r)}) {
      std::string dumped;
      ASSERT_NO_THROW(dumped = dump_json(document));
      EXPECT_EQ(valid_utf8(dumped), dumped);
      EXPECT_TRUE(nlohmann::json::accept(dumped));
    }
    // Markdown (Gradescope's output, and each test's).
    const nlohmann::json gradescope = gradescope_results(r);
    expect_inert_markdown(gradescope["output"].get<std::string>(), text);
    // HTML: nothing of the student's is markup: as many tags as for a harmless name.
    const std::string html = submission_html(r);
    EXPECT_EQ(html.find("<img src=x"), std::string::npos);
    EXPECT_EQ(count_of(html, "<script"), count_of(plain_html, "<script"));
    EXPECT_EQ(count_of(html, "<img"), count_of(plain_html, "<img"));
    EXPECT_EQ(count_of(html, "<a "), count_of(plain_html, "<a "));
    EXPECT_EQ(valid_utf8(html), html);
    // The terminal: no control character but line breaks and tabs, no C1 control.
    const std::string terminal = summary(r, false);
    for (std::size_t i = 0; i < terminal.size(); ++i) {
      const auto byte = static_cast<unsigned char>(terminal[i]);
      EXPECT_FALSE((byte < 0x20 && byte != '\n' && byte != '\t') || byte == 0x7f) << "byte " << int(byte);
      EXPECT_FALSE(byte == 0xc2 && i + 1 < terminal.size() && static_cast<unsigned char>(terminal[i + 1]) >= 0x80 &&
                   static_cast<unsigned char>(terminal[i + 1]) <= 0x9f);
    }
    rows.push_back({text, Verdict::fail, 5, 10, {spec::Term::diffuse}, {MistakeCode{text}}, true, text});
    JUnitCase c;
    c.suite = "phong";
    c.name = text;
    c.failure = text;
    c.details = text + "\n" + text;
    c.type = "fail";
    cases.push_back(c);
  }
  // CSV: one line per student, no control byte, no cell that starts like a formula.
  const std::string csv = class_csv(rows);
  EXPECT_EQ(valid_utf8(csv), csv);
  std::size_t lines = 0;
  for (std::size_t start = 0; start < csv.size();) {
    const std::size_t end = csv.find('\n', start);
    const std::string line = csv.substr(start, end - start);
    start = end + 1;
    ++lines;
    for (char c : line) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << shown(line);
    // Each cell: after its opening quote, if any, not = + - @.
    bool cell_start = true, quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (cell_start) {
        std::size_t at = i;
        if (line[at] == '"') ++at;
        if (at < line.size()) {
          EXPECT_EQ(std::string_view("=+-@").find(line[at]), std::string_view::npos) << shown(line);
        }
        cell_start = false;
      }
      if (line[i] == '"') quoted = !quoted;
      if (line[i] == ',' && !quoted) cell_start = true;
    }
  }
  EXPECT_EQ(lines, rows.size() + 1);  // the header and one line each
  // JUnit: valid against the schema the tests hold (junit-10.xsd's rules).
  const std::string junit = junit_xml(cases);
  EXPECT_EQ(valid_utf8(junit), junit);
  if (!xmllint) GTEST_SKIP() << "xmllint is not installed (scripts/setup-deps --for-tests): the schema check is left out";
  std::ofstream(xml) << junit;
  EXPECT_EQ(std::system(("xmllint --noout --schema " + schema + " " + xml.string() + " 2>&1").c_str()), 0);
  std::filesystem::remove(xml);
}

#ifdef GRADER_HAVE_CMARK
// How many nodes of each kind a CommonMark parser finds in `markdown`, but for plain text and soft
// line breaks (those carry the student's words; every other node is structure).
std::map<std::string, int> structure(const std::string& markdown) {
  std::map<std::string, int> kinds;
  cmark_node* document = cmark_parse_document(markdown.data(), markdown.size(), CMARK_OPT_DEFAULT);
  cmark_iter* walk = cmark_iter_new(document);
  for (cmark_event_type event; (event = cmark_iter_next(walk)) != CMARK_EVENT_DONE;) {
    if (event != CMARK_EVENT_ENTER) continue;
    cmark_node* node = cmark_iter_get_node(walk);
    const cmark_node_type type = cmark_node_get_type(node);
    if (type == CMARK_NODE_TEXT || type == CMARK_NODE_SOFTBREAK) continue;
    ++kinds[cmark_node_get_type_string(node)];
  }
  cmark_iter_free(walk);
  cmark_node_free(document);
  return kinds;
}

std::string listed(const std::map<std::string, int>& kinds) {
  std::string out;
  for (const auto& [kind, n] : kinds) out += kind + " " + std::to_string(n) + ", ";
  return out;
}
#endif

// Every Markdown text the grader writes for Gradescope (the overall output and each test's), read
// by cmark, the reference CommonMark parser: the same headings, links, images, raw HTML, code
// blocks, lists and emphasis as for a harmless name, whatever the student's text holds.
TEST(HostileOutputs, MarkdownParsedByCommonMarkHasOnlyTheGradersStructure) {
#ifndef GRADER_HAVE_CMARK
  GTEST_SKIP() << "libcmark is not installed (scripts/setup-deps --for-tests): the CommonMark check is left out";
#else
  auto texts = [](const Report& r) {
    const nlohmann::json results = gradescope_results(r);
    std::vector<std::string> out = {results["output"].get<std::string>()};
    for (const nlohmann::json& test : results["tests"]) out.push_back(test["output"].get<std::string>());
    return out;
  };
  // A harmless report with a scored term, so that the tests' outputs are there too.
  auto with_term = [](Report r) {
    r.verdict = Verdict::fail;
    r.diagnostics.front().severity = Severity::warning;
    TermReport term;
    term.term = spec::Term::diffuse;
    term.status = TermStatus::wrong;
    term.weight = 1;
    r.terms.push_back(term);
    r.findings.front().term = spec::Term::diffuse;
    return r;
  };
  const std::vector<std::string> plain = texts(with_term(report_with("alice")));
  std::vector<std::map<std::string, int>> expected;
  for (const std::string& markdown : plain) expected.push_back(structure(markdown));
  // What the grader writes: its verdict in bold, the compiler's messages in one code block, a
  // list of findings (cmark names the nodes: "strong", "code_block", "list", "item").
  EXPECT_EQ(expected.front().count("strong"), 1u) << listed(expected.front());
  EXPECT_EQ(expected.front().count("code_block"), 1u) << listed(expected.front());
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_EQ(expected.back().count("item"), 1u) << listed(expected.back());
  for (const char* foreign : {"heading", "link", "image", "html_block", "html_inline"})
    for (const auto& kinds : expected) EXPECT_EQ(kinds.count(foreign), 0u) << foreign;
  std::mt19937 random(20261225);
  for (int round = 0; round < 300; ++round) {
    const std::string text = hostile(random);
    SCOPED_TRACE(shown(text));
    const std::vector<std::string> markdown = texts(with_term(report_with(text)));
    ASSERT_EQ(markdown.size(), expected.size());
    for (std::size_t i = 0; i < markdown.size(); ++i)
      EXPECT_EQ(listed(structure(markdown[i])), listed(expected[i])) << shown(markdown[i]);
  }
#endif
}

}  // namespace
}  // namespace grader::report
