// The front end (frontend.h): glslang compiles each stage, its log read into diagnostics with
// file, line and column, the course's #version rule, and the program's reflection. One thing:
// what glslang says of two shader files.
#include "frontend/frontend.h"

#include <algorithm>
#include <charconv>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>

#include "frontend/glsl_syntax.h"

namespace grader::frontend {
namespace {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t");
  const auto last = s.find_last_not_of(" \t");
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

// GL type enums as reflected by glslang, spelled as in GLSL.
std::string gl_type_name(int gl_type) {
  switch (gl_type) {
    case 0x1406:
      return "float";
    case 0x8B50:
      return "vec2";
    case 0x8B51:
      return "vec3";
    case 0x8B52:
      return "vec4";
    case 0x1404:
      return "int";
    case 0x8B53:
      return "ivec2";
    case 0x8B54:
      return "ivec3";
    case 0x8B55:
      return "ivec4";
    case 0x1405:
      return "uint";
    case 0x8B56:
      return "bool";
    case 0x8B5A:
      return "mat2";
    case 0x8B5B:
      return "mat3";
    case 0x8B5C:
      return "mat4";
    case 0x8B5E:
      return "sampler2D";
    default:
      return "type 0x" + [&] {
        std::ostringstream hex;
        hex << std::hex << gl_type;
        return hex.str();
      }();
  }
}

// The floats (or ints) a value of a reflected GL type holds: a vec3 3, a mat3 9.
int gl_type_components(int gl_type) {
  switch (gl_type) {
    case 0x1406: case 0x1404: case 0x1405: case 0x8B56: case 0x140A:  // float int uint bool double
      return 1;
    case 0x8B50: case 0x8B53: case 0x8DC6: case 0x8B57: case 0x8FFC:  // vec2 ivec2 uvec2 bvec2 dvec2
      return 2;
    case 0x8B51: case 0x8B54: case 0x8DC7: case 0x8B58: case 0x8FFD:  // the same of 3
      return 3;
    case 0x8B52: case 0x8B55: case 0x8DC8: case 0x8B59: case 0x8FFE:  // of 4
      return 4;
    case 0x8B5A:  // mat2
      return 4;
    case 0x8B5B:  // mat3
      return 9;
    case 0x8B5C:  // mat4
      return 16;
    case 0x8B65: case 0x8B67:  // mat2x3 mat3x2
      return 6;
    case 0x8B66: case 0x8B69:  // mat2x4 mat4x2
      return 8;
    case 0x8B68: case 0x8B6A:  // mat3x4 mat4x3
      return 12;
    default:
      return 4;  // a type no varying has in GLSL 3.30: counted as one vec4's slot
  }
}

// What the reflection in glslang's installed headers does not say, read from the texts once:
// the layout(location = N) of each vertex input that has one, and the initializer, as written,
// of each uniform either stage declares with one.
struct Declared {
  std::map<std::string, int> attribute_locations;
  std::map<std::string, std::string> uniform_initializers;
};

Declared read_declarations(const std::string& vertex_text, const std::string& fragment_text) {
  Declared out;
  for (int stage = 0; stage < 2; ++stage) {
    const std::string& text = stage == 0 ? vertex_text : fragment_text;
    const std::optional<glsl::Syntax> syntax = glsl::Syntax::read(text, stage == 1);
    if (!syntax) continue;
    for (const glsl::Variable* v : syntax->global_variables()) {
      if (stage == 0 && v->storage == glsl::Storage::input && v->location >= 0)
        out.attribute_locations[v->name] = v->location;
      if (v->storage == glsl::Storage::uniform && v->initialized)
        out.uniform_initializers.emplace(
            v->name, text.substr(v->initializer_begin, v->initializer_end - v->initializer_begin));
    }
  }
  return out;
}

// A line or column as a compiler reported it (decimal digits), or 0 where it is not one (a
// number past any int, or 0).
int reported_number(const std::string& digits) {
  int value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  return error == std::errc() && end == digits.data() + digits.size() && value > 0 ? value : 0;
}

// A glslang message names no column; where it quotes a token, the token's place in the line
// is the column a person wants.
int column_of(const std::vector<std::string>& lines, int line, const std::string& token) {
  if (token.empty() || line < 1 || line > static_cast<int>(lines.size())) return 0;
  const auto at = lines[static_cast<std::size_t>(line - 1)].find(token);
  return at == std::string::npos ? 0 : static_cast<int>(at) + 1;
}

// A syntax error ("syntax error, unexpected STAR") quotes no token, only the parser's name for
// it. Where that names a punctuation mark that occurs once in the line, its place is the column.
int column_of_unexpected(const std::vector<std::string>& lines, int line, const std::string& message) {
  static const std::regex unexpected(R"(unexpected ([A-Z_]+))");
  static const std::pair<const char*, const char*> spellings[] = {
      {"STAR", "*"},       {"SLASH", "/"},        {"PLUS", "+"},         {"DASH", "-"},
      {"PERCENT", "%"},    {"SEMICOLON", ";"},    {"COMMA", ","},        {"COLON", ":"},
      {"DOT", "."},        {"EQUAL", "="},        {"LEFT_PAREN", "("},   {"RIGHT_PAREN", ")"},
      {"LEFT_BRACE", "{"}, {"RIGHT_BRACE", "}"},  {"LEFT_BRACKET", "["}, {"RIGHT_BRACKET", "]"},
      {"BANG", "!"},       {"TILDE", "~"},        {"QUESTION", "?"},     {"CARET", "^"},
      {"AMPERSAND", "&"},  {"VERTICAL_BAR", "|"}, {"LEFT_ANGLE", "<"},   {"RIGHT_ANGLE", ">"}};
  std::smatch m;
  if (line < 1 || line > static_cast<int>(lines.size()) || !std::regex_search(message, m, unexpected))
    return 0;
  const std::string& text = lines[static_cast<std::size_t>(line - 1)];
  for (const auto& [name, spelling] : spellings) {
    if (m[1] != name) continue;
    const auto at = text.find(spelling);
    if (at == std::string::npos || text.find(spelling, at + 1) != std::string::npos) return 0;
    return static_cast<int>(at) + 1;
  }
  return 0;
}

// "syntax error, unexpected X, expecting COMMA or SEMICOLON" is reported on the line after the
// missing ';'. Say so, in words. `line` is a line of the file (or 0, or past its end).
std::string explain_missing_semicolon(const std::vector<std::string>& lines, int line,
                                      const std::string& message) {
  if (message.find("SEMICOLON") == std::string::npos) return message;
  const int last_line = static_cast<int>(lines.size());
  for (int previous = std::min(line - 1, last_line); previous >= 1; --previous) {
    std::string text = lines[static_cast<std::size_t>(previous - 1)];
    if (const auto comment = text.find("//"); comment != std::string::npos) text.erase(comment);
    text = trim(text);
    if (text.empty()) continue;  // blank, or only a comment
    const char last = text.back();
    if (last != ';' && last != '{' && last != '}')
      return message + " (is a ';' missing at the end of line " + std::to_string(previous) + "?)";
    break;
  }
  return message;
}

// glslang spells types its own way ("' temp 4-component vector of float'"): say them as GLSL.
std::string glsl_type_words(std::string message) {
  static const std::regex qualifiers(
      R"(' (?:temp |const |global |uniform |smooth |flat |in |out |highp |mediump |lowp )+)");
  static const std::regex vector(R"((\d)-component vector of (float|int|uint|bool))");
  static const std::regex matrix(R"((\d)X(\d) matrix of float)");
  message = std::regex_replace(message, qualifiers, "'");
  message = std::regex_replace(message, matrix, "mat$1x$2");
  std::smatch m;
  std::string out;
  auto begin = message.cbegin();
  while (std::regex_search(begin, message.cend(), m, vector)) {
    const std::string base = m[2];
    const std::string prefix = base == "float" ? "" : base == "int" ? "i" : base == "uint" ? "u" : "b";
    out.append(begin, m[0].first);
    out += prefix + "vec" + std::string(m[1]);
    begin = m[0].second;
  }
  out.append(begin, message.cend());
  for (const char* square : {"mat2x2", "mat3x3", "mat4x4"}) {
    const std::string from = square;
    for (std::size_t at; (at = out.find(from)) != std::string::npos;)
      out.replace(at, from.size(), from.substr(0, 4));
  }
  return out;
}

void parse_glslang_log(const std::string& log, const std::string& stage, const ShaderFile& file,
                       std::vector<Diagnostic>& out) {
  static const std::regex placed(R"(^(ERROR|WARNING): (.*?):(\d+): '(.*?)' : *(.*?) *$)");
  static const std::regex plain(R"(^(ERROR|WARNING): (.*?) *$)");
  const std::vector<std::string> lines = split_lines(file.text);
  for (const std::string& entry : split_lines(log)) {
    std::smatch m;
    Diagnostic d;
    d.stage = stage;
    d.where.file = file.name;
    d.source = "glslang";
    if (std::regex_match(entry, m, placed)) {
      d.severity = m[1] == "ERROR" ? Severity::error : Severity::warning;
      d.where.line = reported_number(m[3]);
      const std::string token = m[4];
      std::string message = m[5];
      if (token.empty() && message == "compilation terminated") continue;
      d.where.column = token.empty() ? column_of_unexpected(lines, d.where.line, message)
                                     : column_of(lines, d.where.line, token);
      message = glsl_type_words(token.empty() ? message : "'" + token + "': " + message);
      d.message = explain_missing_semicolon(lines, d.where.line, message);
    } else if (std::regex_match(entry, m, plain)) {
      const std::string message = m[2];
      if (message.find("compilation errors") != std::string::npos ||
          message.find("No code generated") != std::string::npos)
        continue;
      d.severity = m[1] == "ERROR" ? Severity::error : Severity::warning;
      d.message = message;
    } else if (!out.empty() && (entry.starts_with(' ') || entry.starts_with('\t')) && !trim(entry).empty()) {
      // The linker explains on indented lines below its message ("    vertex stage: \" vec3
      // vNormal\""): they belong to it.
      std::string detail = trim(entry);
      for (std::size_t at; (at = detail.find("\" ")) != std::string::npos;) detail.erase(at + 1, 1);
      Diagnostic& last = out.back();
      last.message += (last.message.ends_with(':') ? " " : "; ") + detail;
      continue;
    } else {
      continue;
    }
    out.push_back(std::move(d));
  }
}

// The course's GLSL is the task's ([files] glsl; 3.30 core unless it says otherwise). glslang
// takes the task's version only as the default for a file without a #version, and accepts any
// other version a file names; the grader's GL context may too. A file that names another
// version (or none, which GL reads as 1.10) is refused here, at its #version line, so it is not
// graded under rules the course does not teach.
void check_version(const ShaderFile& file, const std::string& stage, const spec::GlslVersion& glsl,
                   std::vector<Diagnostic>& out) {
  const std::string wanted = std::to_string(glsl.number);
  const std::string line = "#version " + spec::glsl_spelling(glsl);
  const std::string named = glsl.es ? "GLSL ES " + wanted.substr(0, 1) + "." + wanted.substr(1)
                                    : "GLSL " + wanted.substr(0, 1) + "." + wanted.substr(1) + " core";
  static const std::regex directive(R"(^\s*#\s*version\b\s*(\S*)\s*(\S*)\s*(?://.*)?$)");
  const std::vector<std::string> lines = split_lines(file.text);
  Diagnostic d;
  d.stage = stage;
  d.where.file = file.name;
  d.source = "grader";
  d.severity = Severity::error;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::smatch m;
    if (!std::regex_match(lines[i], m, directive)) continue;
    const std::string version = m[1];
    const std::string profile = m[2];
    if (version == wanted && (glsl.es ? profile == "es" : profile.empty() || profile == "core")) return;
    d.where.line = static_cast<int>(i) + 1;
    d.where.column = static_cast<int>(lines[i].find('#')) + 1;
    d.message = "this file asks for '#version " + version + (profile.empty() ? "" : " " + profile) +
                "', but the course's shaders are " + named + ": write '" + line + "' instead";
    out.push_back(std::move(d));
    return;
  }
  d.where.line = 1;
  d.where.column = 1;
  d.message = "this file has no '#version' line, so GL reads it as GLSL 1.10, which the course does not "
              "use: start it with '" + line + "'";
  out.push_back(std::move(d));
}

const EShMessages kMessages = static_cast<EShMessages>(EShMsgCascadingErrors);

}  // namespace

void init_glslang() {
  static std::once_flag once;
  std::call_once(once, [] { glslang::InitializeProcess(); });
}

std::string without_line_directives(const std::string& text) {
  static const std::regex directive(R"(^[ \t]*#[ \t]*line\b)");
  std::string out;
  out.reserve(text.size());
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    if (!std::regex_search(line, directive)) out += line;
    if (end < text.size()) out += '\n';
    start = end + 1;
  }
  return out;
}

std::vector<Diagnostic> parse_driver_log(const std::string& log, const std::string& stage,
                                         const std::string& file) {
  // Mesa: "0:6(2): error: ..."; NVIDIA: "0(6) : error C1008: ..."
  static const std::regex mesa(R"(^\d+:(\d+)\((\d+)\): (error|warning): *(.*)$)");
  static const std::regex nvidia(R"(^\d+\((\d+)\) : (error|warning) [A-Z]\d+: *(.*)$)");
  std::vector<Diagnostic> out;
  for (const std::string& entry : split_lines(log)) {
    std::smatch m;
    Diagnostic d;
    d.stage = stage;
    d.where.file = file;
    d.source = "driver";
    if (std::regex_match(entry, m, mesa)) {
      d.where.line = reported_number(m[1]);
      d.where.column = d.where.line > 0 ? reported_number(m[2]) : 0;
      d.severity = m[3] == "error" ? Severity::error : Severity::warning;
      d.message = m[4];
    } else if (std::regex_match(entry, m, nvidia)) {
      d.where.line = reported_number(m[1]);
      d.severity = m[2] == "error" ? Severity::error : Severity::warning;
      d.message = m[3];
    } else if (!trim(entry).empty()) {
      // Mesa's linker runs its messages together on one line ("error: a.error: b."): one
      // diagnostic each, and after a few, one that counts the rest.
      std::vector<std::string> parts;
      std::string rest = trim(entry);
      if (rest.starts_with("error: ")) rest.erase(0, 7);
      for (std::size_t at; (at = rest.find("error: ")) != std::string::npos;) {
        parts.push_back(trim(rest.substr(0, at)));
        rest.erase(0, at + 7);
      }
      parts.push_back(trim(rest));
      constexpr std::size_t kShown = 3;
      for (std::size_t i = 0; i < parts.size() && i < kShown; ++i) {
        Diagnostic part = d;
        part.message = parts[i];
        part.severity = parts[i].find("warning") != std::string::npos ? Severity::warning : Severity::error;
        out.push_back(std::move(part));
      }
      if (parts.size() > kShown) {
        d.message = "and " + std::to_string(parts.size() - kShown) + " more errors like these";
        d.severity = Severity::error;
        out.push_back(std::move(d));
      }
      continue;
    } else {
      continue;
    }
    out.push_back(std::move(d));
  }
  return out;
}

void take_driver_columns(std::vector<Diagnostic>& diagnostics, const std::vector<Diagnostic>& driver,
                         const ShaderFile* vertex, const ShaderFile* fragment) {
  for (Diagnostic& d : diagnostics) {
    if (d.source != "glslang" || d.where.column > 0 || d.where.line < 1) continue;
    const auto same_place = std::find_if(driver.begin(), driver.end(), [&](const Diagnostic& from) {
      return from.stage == d.stage && from.where.line == d.where.line && from.where.column > 0;
    });
    if (same_place == driver.end()) continue;
    d.where.column = same_place->where.column;
    // Mesa counts columns in its preprocessed text, where a line's indentation has shrunk to
    // one character: a column inside the indentation means the line's first mark.
    const ShaderFile* file = d.stage == "vertex" ? vertex : d.stage == "fragment" ? fragment : nullptr;
    if (file == nullptr) continue;
    const std::vector<std::string> lines = split_lines(file->text);
    if (d.where.line > static_cast<int>(lines.size())) continue;
    const std::string& text = lines[static_cast<std::size_t>(d.where.line - 1)];
    const auto first_mark = text.find_first_not_of(" \t");
    if (first_mark != std::string::npos && d.where.column <= static_cast<int>(first_mark))
      d.where.column = static_cast<int>(first_mark) + 1;
  }
}

bool is_named(const Variable& uniform, const std::string& name) {
  if (uniform.name == name) return true;
  // "name[i]": element i of an array of a plain type.
  if (name.empty() || name.back() != ']') return false;
  const std::size_t open = name.rfind('[');
  if (open == std::string::npos || open == 0) return false;
  const std::string index = name.substr(open + 1, name.size() - open - 2);
  if (index.empty() || index.size() > 4 || !std::all_of(index.begin(), index.end(), ::isdigit)) return false;
  return name.compare(0, open, uniform.name) == 0 && open == uniform.name.size() &&
         std::stoi(index) < uniform.array_size;
}

const Variable* find_uniform(const std::vector<Variable>& uniforms, const std::string& name) {
  for (const Variable& u : uniforms)
    if (is_named(u, name)) return &u;
  return nullptr;
}

// Longer than a screen on purpose: glslang's shader and program objects must live until the
// reflection has been read, so parse, link and reflection stay in one scope.
namespace {

// The linked program's uniforms, attributes and outputs as glslang reflects them, with the
// initializers and locations the declarations give.
void reflect_interface(glslang::TProgram& program, const Declared& declared, Analysis& result) {
  const std::map<std::string, std::string>& initializers = declared.uniform_initializers;
  for (int i = 0; i < program.getNumUniformVariables(); ++i) {
    const glslang::TObjectReflection& u = program.getUniform(i);
    // An array of a plain type is named by its first element ("uWeights[0]"): the array's name.
    // Members of structs and of arrays of structs keep their path ("lights[1].position").
    std::string name = u.name;
    if (name.size() > 3 && name.compare(name.size() - 3, 3, "[0]") == 0) name.resize(name.size() - 3);
    const auto initializer = initializers.find(name);
    result.uniforms.push_back({name, gl_type_name(u.glDefineType), -1, std::max(u.size, 1),
                               initializer == initializers.end() ? "" : initializer->second});
  }
  const std::map<std::string, int>& locations = declared.attribute_locations;
  for (int i = 0; i < program.getNumPipeInputs(); ++i) {
    const glslang::TObjectReflection& in = program.getPipeInput(i);
    if (in.name.rfind("gl_", 0) == 0) continue;
    const auto location = locations.find(in.name);
    result.attributes.push_back(
        {in.name, gl_type_name(in.glDefineType), location == locations.end() ? -1 : location->second});
  }
  for (int i = 0; i < program.getNumPipeOutputs(); ++i) {
    const glslang::TObjectReflection& out = program.getPipeOutput(i);
    if (out.name.rfind("gl_", 0) == 0) continue;
    result.outputs.push_back({out.name, gl_type_name(out.glDefineType)});
  }

}

// What the vertex stage passes on and the fragment stage reads: the outputs of a program of the
// vertex stage alone that a program of the fragment stage alone takes in (the reflection of the
// whole program names only its first stage's inputs and last stage's outputs).
void reflect_varyings(glslang::TShader& vs, glslang::TShader& fs, Analysis& result) {
  glslang::TProgram vertex_only, fragment_only;
  vertex_only.addShader(&vs);
  fragment_only.addShader(&fs);
  // EShReflectionIntermediateIO: a one-stage program's own outputs (or inputs) are its pipe
  // outputs (inputs); without it glslang reflects vertex inputs and fragment outputs only.
  const auto options = static_cast<EShReflectionOptions>(EShReflectionIntermediateIO);
  if (vertex_only.link(kMessages) && vertex_only.buildReflection(options) && fragment_only.link(kMessages) &&
      fragment_only.buildReflection(options)) {
    std::set<std::string> read;
    for (int i = 0; i < fragment_only.getNumPipeInputs(); ++i)
      read.insert(fragment_only.getPipeInput(i).name);
    for (int i = 0; i < vertex_only.getNumPipeOutputs(); ++i) {
      const glslang::TObjectReflection& out = vertex_only.getPipeOutput(i);
      if (out.name.rfind("gl_", 0) == 0 || !read.count(out.name)) continue;
      result.varyings.push_back({out.name, gl_type_name(out.glDefineType)});
      result.varying_components += gl_type_components(out.glDefineType) * std::max(out.size, 1);
    }
  }
}

}  // namespace

Analysis analyze(const ShaderFile& vertex, const ShaderFile& fragment, const spec::GlslVersion& glsl) {
  init_glslang();
  Analysis result;
  glslang::TShader vs(EShLangVertex);
  glslang::TShader fs(EShLangFragment);
  const std::string compiled[2] = {without_line_directives(vertex.text),
                                   without_line_directives(fragment.text)};
  auto compile = [&](glslang::TShader& shader, const ShaderFile& file, const char* stage) {
    const std::string& source = &file == &vertex ? compiled[0] : compiled[1];
    const char* text = source.c_str();
    const int length = static_cast<int>(source.size());
    const char* name = file.name.c_str();
    shader.setStringsWithLengthsAndNames(&text, &length, &name, 1);
    shader.setAutoMapLocations(false);
    // No includer is given: glslang refuses #include, which is what we want.
    const bool ok = shader.parse(GetDefaultResources(), glsl.number, glsl.es ? EEsProfile : ECoreProfile, false,
                                 false, kMessages);
    parse_glslang_log(shader.getInfoLog(), stage, file, result.diagnostics);
    const std::size_t before = result.diagnostics.size();
    check_version(file, stage, glsl, result.diagnostics);
    return ok && result.diagnostics.size() == before;
  };
  result.vertex_compiled = compile(vs, vertex, "vertex");
  result.fragment_compiled = compile(fs, fragment, "fragment");
  if (!result.vertex_compiled || !result.fragment_compiled) return result;

  glslang::TProgram program;
  program.addShader(&vs);
  program.addShader(&fs);
  result.linked = program.link(kMessages);
  ShaderFile link_file{"", program.getInfoLog()};
  parse_glslang_log(program.getInfoLog(), "link", link_file, result.diagnostics);
  if (!result.linked) return result;

  program.buildReflection(EShReflectionDefault | EShReflectionSeparateBuffers);
  const Declared declared = read_declarations(compiled[0], compiled[1]);
  reflect_interface(program, declared, result);
  reflect_varyings(vs, fs, result);
  return result;
}

}  // namespace grader::frontend
