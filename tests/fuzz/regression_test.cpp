// Every input a fuzzer found to crash a reader (tests/data/fuzz/<target>/, one file each, named
// for what it is) is run again here: it must come back as a problem or a diagnostic. A crash
// here takes the test binary down, which fails the suite.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/files.h"
#include "targets.h"

using grader::support::read_file;

namespace grader::fuzz {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegression, EveryInputAFuzzerFoundIsReadWithoutACrash) {
  const fs::path root = fs::path(GRADER_SOURCE_DIR) / "tests" / "data" / "fuzz";
  std::size_t inputs = 0;
  for (const Target& target : kTargets) {
    ASSERT_TRUE(fs::is_directory(root / target.name)) << root / target.name;
    for (const auto& entry : fs::directory_iterator(root / target.name)) {
      if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
      SCOPED_TRACE(entry.path().string());
      const std::string bytes = read_file(entry.path());
      target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++inputs;
    }
  }
  EXPECT_GT(inputs, 0u);
}

}  // namespace
}  // namespace grader::fuzz
