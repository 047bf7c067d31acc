#include "targets.h"

#include <string>

#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "frontend/frontend.h"
#include "frontend/glsl_syntax.h"
#include "report/gradescope.h"
#include "report/html.h"
#include "report/json.h"
#include "report/junit.h"
#include "report/markup.h"
#include "report/prairielearn.h"
#include "report/summary.h"
#include "report/text.h"
#include "scene/mesh.h"
#include "spec/task.h"

namespace grader::fuzz {

namespace {

std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A vertex shader of the course's interface, for inputs that are only a fragment shader.
const char* const kVertex =
    "#version 330 core\n"
    "in vec3 aPosition;\n"
    "in vec3 aNormal;\n"
    "uniform mat4 uProjectionMatrix;\n"
    "uniform mat4 uModelViewMatrix;\n"
    "uniform mat3 uNormalMatrix;\n"
    "out vec3 vNormal;\n"
    "out vec3 vPosition;\n"
    "void main() {\n"
    "  vec4 p = uModelViewMatrix * vec4(aPosition, 1.0);\n"
    "  vPosition = p.xyz;\n"
    "  vNormal = uNormalMatrix * aNormal;\n"
    "  gl_Position = uProjectionMatrix * p;\n"
    "}\n";

}  // namespace

void task_file(const std::uint8_t* data, std::size_t size) {
  // As if beside the shipped tasks, so that a task file's "../../reference/<task>" exists and
  // the reader goes on to the terms, lights and scenes after it.
  [[maybe_unused]] auto task =
      spec::parse_task(text_of(data, size), GRADER_SOURCE_DIR "/tasks/fuzz/task.toml");
}

void obj(const std::uint8_t* data, std::size_t size) {
  [[maybe_unused]] auto mesh = scene::parse_obj(text_of(data, size), "fuzz.obj");
}

void frontend(const std::uint8_t* data, std::size_t size) {
  const std::string text = text_of(data, size);
  const auto nul = text.find('\0');
  const frontend::ShaderFile vertex{"fuzz_vert.glsl",
                                    nul == std::string::npos ? kVertex : text.substr(0, nul)};
  const frontend::ShaderFile fragment{"fuzz_frag.glsl",
                                      nul == std::string::npos ? text : text.substr(nul + 1)};
  [[maybe_unused]] auto analysis = frontend::analyze(vertex, fragment);
  // The grader's own GLSL reader, on any text (it is given only what glslang compiled, but
  // must never crash or recurse without bound whatever it is given).
  [[maybe_unused]] auto syntax = frontend::glsl::Syntax::read(fragment.text, true);
  [[maybe_unused]] auto log = frontend::parse_driver_log(text, "fragment", fragment.name);
}

namespace {

// A violated invariant: said on stderr, then a crash, which libFuzzer reports with the input.
void require(bool holds, const char* what) {
  if (holds) return;
  std::fprintf(stderr, "writers: %s\n", what);
  std::abort();
}

bool has_control(std::string_view text, bool allow_line_breaks) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (allow_line_breaks && (byte == '\n' || byte == '\t')) continue;
    if (byte < 0x20 || byte == 0x7f) return true;
    if (byte == 0xc2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
        static_cast<unsigned char>(text[i + 1]) <= 0x9f)
      return true;
  }
  return false;
}

}  // namespace

void writers(const std::uint8_t* data, std::size_t size) {
  // Up to four texts, split at NUL bytes: the folder, the file, the compiler's message, a finding.
  std::vector<std::string> parts(4);
  std::size_t part = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0 && part + 1 < parts.size()) {
      ++part;
      continue;
    }
    parts[part] += static_cast<char>(data[i]);
  }
  Report r;
  r.task = "phong";
  r.submission = "class/" + parts[0];
  r.verdict = Verdict::compile_error;
  r.max_score = 10;
  Diagnostic d;
  d.stage = "fragment";
  d.where = {parts[0] + "/" + parts[1], 3, 7};
  d.message = parts[2];
  r.diagnostics.push_back(d);
  Finding f;
  f.severity = Severity::warning;
  f.code = Rule::interface_unknown_uniform;
  f.message = parts[3];
  f.hint = parts[3];
  r.findings.push_back(f);
  r.sources.push_back({parts[1], parts[2]});
  using report::valid_utf8;
  for (const nlohmann::json& document :
       {report::to_json(r), report::gradescope_results(r), report::prairielearn_results(r)}) {
    const std::string dumped = report::dump_json(document);
    require(valid_utf8(dumped) == dumped && nlohmann::json::accept(dumped), "a JSON document is not valid");
  }
  const std::string html = report::submission_html(r);
  require(valid_utf8(html) == html, "the HTML is not UTF-8");
  const std::string terminal = report::summary(r, false);
  require(valid_utf8(terminal) == terminal, "the terminal text is not UTF-8");
  require(!has_control(terminal, true), "the terminal text holds a control character");
  report::StudentRow row{parts[0], Verdict::fail, 5, 10, {spec::Term::diffuse}, {report::parse_code(parts[3])}, true, parts[0]};
  const std::string csv = report::class_csv({row});
  require(valid_utf8(csv) == csv, "the CSV is not UTF-8");
  const std::string line = csv.substr(csv.find('\n') + 1);
  require(line.find('\n') == line.size() - 1, "a CSV row spans lines");
  require(!has_control(line.substr(0, line.size() - 1), false), "a CSV row holds a control byte");
  const std::size_t first = line[0] == '"' ? 1 : 0;
  require(first >= line.size() || std::string_view("=+-@").find(line[first]) == std::string_view::npos,
          "a CSV cell starts like a formula");
  report::JUnitCase c{"phong", parts[0], parts[2], false, "fail", parts[3], 1.0};
  const std::string junit = report::junit_xml({c});
  require(valid_utf8(junit) == junit, "the JUnit text is not UTF-8");
  require(junit.find("\xef\xbf\xbe") == std::string::npos && junit.find("\xef\xbf\xbf") == std::string::npos,
          "the JUnit text holds U+FFFE or U+FFFF");
  require(!has_control(junit, true), "the JUnit text holds a control character");
}

}  // namespace grader::fuzz

