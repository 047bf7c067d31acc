#include "runner/submission_files.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

// True when every byte sequence is well-formed UTF-8 (ASCII included).
bool valid_utf8(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t extra = 0;
    if (c < 0x80)
      extra = 0;
    else if ((c >> 5) == 0x6)
      extra = 1;
    else if ((c >> 4) == 0xE)
      extra = 2;
    else if ((c >> 3) == 0x1E)
      extra = 3;
    else
      return false;
    if (i + extra >= text.size()) return false;  // a sequence cut off at the end
    for (std::size_t k = 1; k <= extra; ++k)
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return false;
    i += extra + 1;
  }
  return true;
}

}  // namespace

std::expected<std::string, Diagnostic> read_shader_file(const std::string& path,
                                                        const std::string& display_name,
                                                        const std::string& stage, const std::string& folder) {
  Diagnostic d;
  d.stage = stage;
  d.file = display_name;
  d.source = "grader";
  auto problem = [&](std::string message) {
    d.message = std::move(message);
    return std::unexpected(d);
  };
  std::error_code ec;
  const fs::file_status link_status = fs::symlink_status(path, ec);
  if (ec || !fs::exists(link_status))
    return problem("the file " + display_name + " is missing; the task expects it in the submission");
  if (!folder.empty()) {
    const fs::path real = fs::weakly_canonical(path, ec);
    const fs::path root = fs::weakly_canonical(folder, ec);
    const auto rel = real.lexically_relative(root);
    if (ec || rel.empty() || rel.native().starts_with(".."))
      return problem(display_name +
                     " is a link to a file outside the submission folder; submit the file itself");
  }
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::is_regular_file(status)) return problem(display_name + " is not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) return problem("cannot read " + display_name);
  if (size > kMaxShaderBytes)
    return problem(display_name + " is " + std::to_string(size / 1024) +
                   " KiB; shader files may be at most " + std::to_string(kMaxShaderBytes / 1024) + " KiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) return problem("cannot read " + display_name);
  std::ostringstream text;
  text << in.rdbuf();
  std::string content = text.str();
  if (content.find('\0') != std::string::npos)
    return problem(display_name + " is not a text file (it holds NUL bytes)");
  if (!valid_utf8(content))
    return problem(display_name + " is not UTF-8 text; save it as UTF-8 (plain ASCII is fine)");
  if (content.empty()) return problem(display_name + " is empty");
  return content;
}

}  // namespace grader::runner
