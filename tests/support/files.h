// A file's whole text for a test to look at, read as bytes; empty when it cannot be read (the
// test's expectations then say what is missing).
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace grader::support {

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace grader::support
