// `grader mutate` and `verify --mutants` end to end: every mutant of a task's reference graded as
// a class, the figures in JSON, the killed mutants no library mistake explains written as
// drafts, and a blind spot of a course's scenes named with the battery's scene that catches it.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "e2e/command.h"
#include "support/files.h"
#include "support/temp_folder.h"

using grader::support::read_file;

namespace grader::testing {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(GRADER_SOURCE_DIR) + "/tests/data/";

class Mutate : public grader::support::TempFolderTest {};

}  // namespace
}  // namespace grader::testing

namespace grader::testing {
namespace {

// `grader mutate phong`: every mutant graded; the figures in JSON; the survivors explained.
TEST_F(Mutate, PhongsMutantsAreKilledOrExplainedAndTheUnexplainedBecomeDrafts) {
  const fs::path drafts = dir_ / "drafts";
  const CommandResult r = run_grader("mutate phong --json - --no-cache --library " + drafts.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;  // no blind spot
  const auto json_start = r.output.find("[\n");
  ASSERT_NE(json_start, std::string::npos) << r.output;
  const nlohmann::json runs = nlohmann::json::parse(r.output.substr(json_start));
  ASSERT_EQ(runs.size(), 1u);
  const nlohmann::json& phong = runs[0];
  EXPECT_EQ(phong["task"], "phong");
  EXPECT_GE(phong["all"]["mutants"].get<int>(), 40);
  EXPECT_EQ(phong["all"]["blind_spots"], 0);
  EXPECT_EQ(phong["all"]["invalid"], 0);
  EXPECT_GE(phong["operators"].size(), 10u);
  std::map<std::string, std::string> fate;
  for (const nlohmann::json& m : phong["mutants"]) fate[m["change"].get<std::string>()] = m["fate"];
  // reflect(-l, -n) is reflect(-l, n): the same highlight.
  EXPECT_EQ(fate["fragment line 60: n -> -n"], "equivalent");
  // A tenth of the ambient term is under the 3/255 floor in every pixel, but of one sign over the
  // whole term: the bias rule kills it (docs/judging.md section 5).
  EXPECT_EQ(fate["fragment line 68: ambient -> (0.9 * ambient)"], "killed");
  EXPECT_EQ(fate["fragment line 51: max(nDotL, 0.0) -> nDotL"], "killed");
  // The killed mutants that no library mistake names became draft mistake folders: the two
  // files and a mistake.toml with the wrong terms and a message left to write. The library's
  // own diffuse.not_clamped explains the dropped clamp, so it has no draft.
  std::size_t folders = 0;
  for (const auto& entry : fs::directory_iterator(drafts)) {
    ++folders;
    EXPECT_TRUE(fs::exists(entry.path() / "phong_vert.glsl")) << entry.path();
    EXPECT_TRUE(fs::exists(entry.path() / "phong_frag.glsl")) << entry.path();
    const std::string toml = read_file(entry.path() / "mistake.toml");
    EXPECT_NE(toml.find("terms = [\""), std::string::npos) << toml;
    EXPECT_NE(toml.find("message = \"\""), std::string::npos) << toml;
  }
  EXPECT_GT(folders, 10u);
  EXPECT_FALSE(fs::exists(drafts / "drop_clamp-fragment-51"));
}

}  // namespace
}  // namespace grader::testing

namespace grader::testing {
namespace {

// `verify --mutants`: a blind spot of the task's scenes fails verify and says which scene of
// the battery catches it. The world-space course has one: its highlight's clamp dropped shows
// only on a coarse mesh, which none of its scenes has.
TEST_F(Mutate, VerifyWithMutantsFailsOnABlindSpotAndNamesTheSceneThatCatchesIt) {
  const CommandResult r = run_grader("verify " + kData + "course-world --mutants --no-cache");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("BAD   blind spot"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(
                "max(dot(n, h), 0.0) -> (dot(n, h))  (the battery's battery-coarse-sphere/both catches it)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("task course-world: mutants by operator"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace grader::testing
