#include "session/submission_files.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "report/markup.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

// 262145 -> "262,145".
std::string with_commas(std::uintmax_t value) {
  std::string digits = std::to_string(value), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string hex_byte(unsigned char byte) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", byte);
  return text;
}

// The line and column (1-based, in characters) of the byte at `at`.
std::pair<int, int> place_of(const std::string& text, std::size_t at) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0) != 0x80) {  // continuation bytes belong to the character before
      ++column;
    }
  }
  return {line, column};
}

// The first character outside the ASCII range that is not inside a comment or a preprocessor
// line (GLSL 3.30 code is ASCII; comments may hold any text), or npos.
std::size_t first_non_ascii_code(const std::string& text) {
  enum { code, line_comment, block_comment, directive } state = code;
  bool line_start = true;  // only blanks so far on this line
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const char next = i + 1 < text.size() ? text[i + 1] : '\0';
    switch (state) {
      case code:
        if (c == '/' && next == '/') {
          state = line_comment;
          ++i;
        } else if (c == '/' && next == '*') {
          state = block_comment;
          ++i;
        } else if (c == '#' && line_start) {
          state = directive;
        } else if (static_cast<unsigned char>(c) >= 0x80) {
          return i;
        }
        break;
      case line_comment:
      case directive:
        if (c == '\n' && (i == 0 || text[i - 1] != '\\')) state = code;
        break;
      case block_comment:
        if (c == '*' && next == '/') {
          state = code;
          ++i;
        }
        break;
    }
    if (c == '\n')
      line_start = true;
    else if (c != ' ' && c != '\t' && c != '\r')
      line_start = false;
  }
  return std::string::npos;
}

}  // namespace

namespace {

// A shader over the size limit, with its size: a file's on disk or an upload's.
std::string too_large(const std::string& display_name, std::uintmax_t size) {
  return display_name + " is " + with_commas(size) + " bytes; shader files may be at most " +
         with_commas(kMaxShaderBytes) + " bytes (" + std::to_string(kMaxShaderBytes / 1024) + " KiB)";
}

// What stops a path from being read as the shader file, in words: missing, a link out of the
// folder or to nowhere, a folder, a device, too large. Nothing when it is a regular file.
std::optional<std::string> file_problem(const std::string& path, const std::string& display_name,
                                        const std::string& folder) {
  std::error_code ec;
  const fs::file_status link_status = fs::symlink_status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)  // e.g. a folder nobody may read
    return "cannot read " + display_name + " (" + ec.message() +
           "); check that the submission folder and the file may be read";
  if (ec || !fs::exists(link_status))
    return "the file " + display_name + " is missing; the task expects it in the submission";
  const bool is_link = fs::is_symlink(link_status);
  const fs::file_status status = fs::status(path, ec);
  if (is_link && ec == std::errc::too_many_symbolic_link_levels)
    return display_name + " is a link that leads back to itself (a loop of links); submit the file itself";
  if (!folder.empty()) {
    std::error_code canonical_ec;
    const fs::path real = fs::weakly_canonical(path, canonical_ec);
    const fs::path root = fs::weakly_canonical(folder, canonical_ec);
    const auto rel = real.lexically_relative(root);
    if (canonical_ec || rel.empty() || rel.native().starts_with(".."))
      return display_name + " is a link to a file outside the submission folder; submit the file itself";
  }
  if (is_link && (ec == std::errc::no_such_file_or_directory || !fs::exists(status)))
    return display_name + " is a link to a file that does not exist; submit the file itself";
  if (ec && ec != std::errc::no_such_file_or_directory)
    return "cannot read " + display_name + " (" + ec.message() + ")";
  if (fs::is_directory(status)) return display_name + " is a folder; the task expects a file of that name";
  if (!fs::is_regular_file(status))
    return display_name + " is not a regular file (a device, pipe or socket); submit the file itself";
  const auto size = fs::file_size(path, ec);
  if (ec) return "cannot read " + display_name + " (" + ec.message() + ")";
  if (size > kMaxShaderBytes) return too_large(display_name, size);
  return std::nullopt;
}

// What stops a file's text from being GLSL source, in words and at the byte where it starts:
// NUL bytes, bytes that are not UTF-8, a byte-order mark, a character GLSL code may not hold.
std::optional<std::pair<std::size_t, std::string>> text_problem(const std::string& content,
                                                                const std::string& display_name) {
  if (const auto nul = content.find('\0'); nul != std::string::npos)
    return std::pair{nul, display_name + " is not a text file (it holds NUL bytes)"};
  for (std::size_t i = 0; i < content.size();) {
    const std::size_t n = report::utf8_sequence_length(content, i);
    if (n == 0)
      return std::pair{i, display_name + " is not UTF-8 text: the byte " +
                              hex_byte(static_cast<unsigned char>(content[i])) +
                              " here is not UTF-8 (an editor saved it as Latin-1 or Windows-1252?); save the "
                              "file as UTF-8 (plain ASCII is fine)"};
    i += n;
  }
  if (content.starts_with("\xEF\xBB\xBF"))
    return std::pair{std::size_t{0},
                     display_name +
                         " starts with a byte-order mark (an invisible character some editors put first), "
                         "which GLSL does not accept; save the file as UTF-8 without BOM"};
  if (const std::size_t odd = first_non_ascii_code(content); odd != std::string::npos) {
    const std::string character = content.substr(odd, report::utf8_sequence_length(content, odd));
    return std::pair{odd, "the character '" + character +
                              "' is not allowed in GLSL code, which is plain ASCII "
                              "(comments may hold any text); a curly quote or an accented letter often comes "
                              "from copying code out of a document: type it again"};
  }
  return std::nullopt;
}

// The grader's own diagnostic about a shader file of `stage`, shown as `display_name`.
std::unexpected<Diagnostic> file_diagnostic(const std::string& display_name, const std::string& stage,
                                            std::string message, int line = 0, int column = 0) {
  Diagnostic d;
  d.stage = stage;
  d.where.file = display_name;
  d.where.line = line;
  d.where.column = column;
  d.source = "grader";
  d.message = std::move(message);
  return std::unexpected(std::move(d));
}

}  // namespace

std::expected<std::string, Diagnostic> read_shader_file(const std::string& path,
                                                        const std::string& display_name,
                                                        const std::string& stage, const std::string& folder) {
  auto problem = [&](std::string message) { return file_diagnostic(display_name, stage, std::move(message)); };
  if (std::optional<std::string> refused = file_problem(path, display_name, folder)) return problem(*refused);
  std::ifstream in(path, std::ios::binary);
  if (!in) return problem("cannot read " + display_name + "; check that the file may be read");
  std::ostringstream text;
  text << in.rdbuf();
  std::string content = text.str();
  if (in.bad()) return problem("cannot read " + display_name);
  return check_shader_text(std::move(content), display_name, stage);
}

std::expected<std::string, Diagnostic> check_shader_text(std::string text, const std::string& display_name,
                                                         const std::string& stage) {
  auto problem = [&](std::string message) { return file_diagnostic(display_name, stage, std::move(message)); };
  if (text.empty()) return problem(display_name + " is empty");
  if (text.size() > kMaxShaderBytes) return problem(too_large(display_name, text.size()));
  if (auto bad = text_problem(text, display_name)) {
    const auto [line, column] = place_of(text, bad->first);
    return file_diagnostic(display_name, stage, std::move(bad->second), line, column);
  }
  return text;
}

std::string upload_name(const std::string& given, const std::string& fallback) {
  constexpr std::size_t kMaxName = 100;
  const std::size_t slash = given.find_last_of("/\\");
  std::string name = slash == std::string::npos ? given : given.substr(slash + 1);
  for (char& c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || c == '"' || c == '\'' || c == '`') c = '_';
  }
  if (name.size() > kMaxName) {
    std::size_t cut = kMaxName;
    while (cut > 0 && (static_cast<unsigned char>(name[cut]) & 0xC0) == 0x80) --cut;  // a character's start
    name.resize(cut);
  }
  // Not UTF-8 (a name from a Latin-1 machine): shown as its bytes would mislead, so not shown.
  for (std::size_t i = 0; i < name.size();) {
    const std::size_t n = report::utf8_sequence_length(name, i);
    if (n == 0) return fallback;
    i += n;
  }
  if (name.empty() || name == "." || name == "..") return fallback;
  return name;
}

namespace {

// Folders a project upload holds that never hold the submission: version control, macOS's
// resource forks, packages, and any hidden folder (an editor's, a tool's).
bool skipped_folder(const std::string& name) {
  return name.empty() || name[0] == '.' || name == "__MACOSX" || name == "node_modules";
}

// `name` in lower case, without the spaces at its ends: how a near miss of a file name looks
// (PHONG_FRAG.GLSL from Windows or macOS, "phong_frag.glsl " with a space).
std::string loosely(std::string name) {
  while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.pop_back();
  while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.erase(name.begin());
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name;
}

}  // namespace

namespace {

// What a search below the folder found: the files of the task's names at the shallowest depth
// that has any (the candidates), and for the message the shader files, the near misses of the
// names, the links to folders (not followed), and whether it stopped short.
struct SearchFound {
  std::vector<std::string> candidates, shaders, near_misses, links;
  std::size_t seen = 0;
  bool cut_short = false;
  std::chrono::steady_clock::time_point start;
};

// Below the folder, breadth first (the shallowest folders, where shaders are, first), skipping
// what never holds a submission; bounded in entries and in time.
SearchFound search_below(const std::string& folder, const std::vector<std::string>& names,
                         const SearchLimits& limits) {
  SearchFound found;
  std::vector<std::string> loose_names;
  for (const std::string& name : names) loose_names.push_back(loosely(name));
  std::vector<fs::path> level = {fs::path(folder)};
  found.start = std::chrono::steady_clock::now();
  for (int depth = 0; !level.empty() && found.candidates.empty() && !found.cut_short; ++depth) {
    std::vector<fs::path> next;
    for (const fs::path& dir : level) {
      std::error_code dir_ec;
      fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, dir_ec);
      for (; !dir_ec && it != fs::directory_iterator(); it.increment(dir_ec)) {
        if (++found.seen > limits.entries || std::chrono::steady_clock::now() - found.start > limits.time) {
          found.cut_short = true;
          break;
        }
        const fs::path& p = it->path();
        const std::string file = p.filename().string();
        std::error_code type_ec;
        // A link to a folder is not followed (it could lead out of the submission).
        if (it->is_directory(type_ec)) {
          if (it->is_symlink(type_ec))
            found.links.push_back(p.lexically_relative(folder).generic_string());
          else if (!skipped_folder(file))
            next.push_back(p);
          continue;
        }
        if (!it->is_regular_file(type_ec) && !it->is_symlink(type_ec)) continue;
        const std::string relative = p.lexically_relative(folder).generic_string();
        if (std::find(names.begin(), names.end(), file) != names.end()) {
          if (depth > 0) found.candidates.push_back(relative);  // the folder's own is found above
        } else if (std::find(loose_names.begin(), loose_names.end(), loosely(file)) != loose_names.end()) {
          found.near_misses.push_back(relative);
        }
        const std::string extension = p.extension().string();
        for (const char* shader : {".glsl", ".vert", ".frag", ".vs", ".fs", ".vsh", ".fsh"})
          if (extension == shader) found.shaders.push_back(relative);
      }
      if (found.cut_short) break;
    }
    std::sort(next.begin(), next.end());
    level = std::move(next);
  }
  for (std::vector<std::string>* list : {&found.candidates, &found.shaders, &found.near_misses, &found.links})
    std::sort(list->begin(), list->end());
  return found;
}

// "a, b and c": at most eight files, then how many more.
std::string listing(const std::vector<std::string>& files, const char* last) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(files.size(), 8);
  for (std::size_t i = 0; i < shown; ++i)
    out += (i == 0 ? "" : i + 1 == shown && files.size() <= 8 ? last : ", ") + files[i];
  if (files.size() > 8) out += ", and " + std::to_string(files.size() - 8) + " more";
  return out;
}

// Why the search found no one file: several at one depth, or none, with what it found instead.
FileProblem not_found(const SearchFound& found, const std::vector<std::string>& names, const std::string& stage,
                      const SearchLimits& limits) {
  const std::string& name = names.front();
  // "phong_frag.glsl", or "default_frag.glsl or phong_frag.glsl" for a task that takes either.
  const std::string accepted = listing(names, " or ");
  FileProblem problem;
  Diagnostic& d = problem.diagnostic;
  d.stage = stage;
  d.where.file = name;
  d.source = "grader";
  if (found.candidates.size() > 1) {
    d.message = "the submission holds " + std::to_string(found.candidates.size()) + " files named " + accepted +
                " at the same depth (" + listing(found.candidates, ", ") +
                "); the grader cannot tell which to grade: keep one";
    return problem;
  }
  problem.missing = true;
  if (!found.near_misses.empty())
    d.message = "the file " + accepted + " is missing, but the submission holds " +
                listing(found.near_misses, ", ") +
                ", which differs only in upper and lower case or in spaces at its ends: rename it to " + name;
  else if (found.shaders.empty())
    d.message = "the file " + accepted +
                " is missing; the task expects it in the submission, and the submission holds "
                "no shader file" +
                (found.cut_short ? " where the grader looked" : " at all");
  else
    d.message = "the file " + accepted + " is missing; the task expects it in the submission, which holds " +
                listing(found.shaders, ", ") + ": rename yours to " + name;
  if (!found.links.empty())
    d.message += " (the grader follows no link to a folder, and the submission has " +
                 listing(found.links, " and ") + ": put the files themselves there)";
  if (found.cut_short)
    d.message += ". The search stopped after " +
                 std::to_string(limits.entries < found.seen ? limits.entries : found.seen) + " entries" +
                 (std::chrono::steady_clock::now() - found.start > limits.time ? " (its time ran out)" : "") +
                 " without reaching every folder: put the shader files at the top of the submission, or leave "
                 "build folders and copies of other projects out";
  return problem;
}

}  // namespace

std::expected<std::string, FileProblem> find_shader_file(const std::string& folder,
                                                         const std::vector<std::string>& names,
                                                         const std::string& stage, const SearchLimits& limits) {
  std::error_code ec;
  for (const std::string& name : names)
    if (fs::exists(fs::symlink_status(fs::path(folder) / name, ec))) return name;
  const SearchFound found = search_below(folder, names, limits);
  if (found.candidates.size() == 1) return found.candidates.front();
  return std::unexpected(not_found(found, names, stage, limits));
}

std::expected<FolderFile, FileProblem> read_folder_file(const std::string& folder,
                                                        const std::vector<std::string>& names,
                                                        const std::string& stage) {
  auto found = find_shader_file(folder, names, stage, SearchLimits{});
  if (!found) return std::unexpected(found.error());
  auto text = read_shader_file((fs::path(folder) / *found).string(), *found, stage, folder);
  if (!text) return std::unexpected(FileProblem{text.error(), false});
  return FolderFile{*found, std::move(*text)};
}

Result<std::array<std::string, 2>> read_task_files(const spec::Task& task, const std::string& folder,
                                                   const std::string& what) {
  std::array<std::string, 2> sources;
  const std::string names[2] = {task.vertex_file, task.fragment_file};
  for (int i = 0; i < 2; ++i) {
    auto text = read_shader_file((fs::path(folder) / names[i]).string(), names[i],
                                 i == 0 ? "vertex" : "fragment", "");
    if (!text) return fail("task '" + task.name + "': " + what + " " + text.error().message);
    sources[static_cast<std::size_t>(i)] = *text;
  }
  return sources;
}

std::string insert_after_version(const std::string& source, std::string lines) {
  // The first #version directive that starts a line (comments may come before it).
  std::size_t at = 0;
  for (std::size_t found = source.find("#version"); found != std::string::npos;
       found = source.find("#version", found + 1)) {
    const std::size_t line_start = source.rfind('\n', found);
    const std::size_t from = line_start == std::string::npos ? 0 : line_start + 1;
    if (source.find_first_not_of(" \t", from) != found) continue;
    const std::size_t eol = source.find('\n', found);
    at = eol == std::string::npos ? source.size() : eol + 1;
    break;
  }
  if (at == source.size() && !source.empty() && source.back() != '\n') lines.insert(lines.begin(), '\n');
  std::string out = source;
  out.insert(at, lines);
  return out;
}

Result<std::array<std::string, 2>> read_mistake_files(const spec::Task& task, const spec::Mistake& mistake,
                                                      const std::string& value) {
  Result<std::array<std::string, 2>> files = read_task_files(task, mistake.folder, "mistake");
  if (!files || !mistake.parameter) return files;
  const std::string line =
      "#define " + mistake.parameter->name + " " + spec::parameter_value(*mistake.parameter, value) + "\n";
  for (std::string& text : *files) text = insert_after_version(text, line);
  return files;
}

Result<void> write_mistake_files(const spec::Task& task, const spec::Mistake& mistake, const std::string& value,
                                 const std::string& folder) {
  Result<std::array<std::string, 2>> files = read_mistake_files(task, mistake, value);
  if (!files) return std::unexpected(files.error());
  std::error_code ec;
  fs::create_directories(folder, ec);
  const std::string names[2] = {task.vertex_file, task.fragment_file};
  for (std::size_t i = 0; i < 2; ++i) {
    const fs::path path = fs::path(folder) / names[i];
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << (*files)[i];
    if (!out.flush()) return fail("cannot write " + path.string());
  }
  return {};
}

}  // namespace grader::runner
