// Partial credit ([score] credit = "partial", docs/judging.md section 9), as an instructor turns
// it on: a copy of the shipped phong task made partial grades a normal left unrenormalized, a
// mistake that shows on a share of the coarse sphere's pixels, and gives its wrong terms part of
// their weight, where the shipped task (all or nothing) gives them none.
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "command.h"
#include "support/files.h"
#include "support/temp_folder.h"

namespace grader::testing {
namespace {

namespace fs = std::filesystem;

const std::string kSource = GRADER_SOURCE_DIR;

// The shipped phong task as a task file of its own in `folder`, the folders it names relative
// to its own (the reference, the meshes) named from the source tree, with `extra` after it.
fs::path phong_with(const fs::path& folder, const std::string& extra) {
  std::string text = support::read_file(kSource + "/tasks/phong/task.toml");
  text = std::regex_replace(text, std::regex("\"\\.\\./\\.\\./"), "\"" + kSource + "/");
  text = std::regex_replace(text, std::regex("\"\\.\\./"), "\"" + kSource + "/tasks/");
  std::ofstream(folder / "task.toml") << text << "\n" << extra;
  return folder / "task.toml";
}

TEST(PartialCredit, ANormalNotRenormalizedEarnsPartOfItsWeightAndNotFullMarks) {
  const support::ScopedTestFolder folder;
  const fs::path task = phong_with(folder.path(), "[score]\ncredit = \"partial\"\n");
  const std::string sample = kSource + "/submissions/phong/mistake-normal-not-renormalized";
  const fs::path shipped_json = folder.path() / "shipped.json", partial_json = folder.path() / "partial.json";
  const CommandResult shipped =
      run_grader("check phong " + sample + " --no-cache --json " + shipped_json.string());
  ASSERT_EQ(shipped.exit_code, 1) << shipped.output;
  const CommandResult partial =
      run_grader("check " + task.string() + " " + sample + " --no-cache --json " + partial_json.string() +
                 " --gradescope " + (folder.path() / "results.json").string());
  ASSERT_EQ(partial.exit_code, 1) << partial.output;
  const nlohmann::json all = read_json(shipped_json), part = read_json(partial_json);

  // The judging is the same; only the score's rule differs, and each report says which it is.
  EXPECT_EQ(all.at("verdict"), part.at("verdict"));
  for (const auto& [name, term] : all.at("terms").items())
    EXPECT_EQ(term.at("status"), part.at("terms").at(name).at("status")) << name;
  EXPECT_EQ(all.at("credit"), nlohmann::json({{"rule", "all_or_nothing"}}));
  EXPECT_EQ(part.at("credit"),
            nlohmann::json({{"rule", "partial"}, {"widely", 0.25}, {"far", 0.5}, {"most", 0.9}}));

  // Diffuse and specular are wrong: nothing by the shipped rule, part of their weight here, at
  // most 0.9 of it.
  double weight = 0, earned = 0;
  for (const char* name : {"diffuse", "specular"}) {
    ASSERT_EQ(part.at("terms").at(name).at("status"), "wrong") << part.dump(2);
    EXPECT_EQ(all.at("terms").at(name).at("credit"), 0.0) << name;
    const double credit = part.at("terms").at(name).at("credit").get<double>();
    EXPECT_GT(credit, 0.0) << name;
    EXPECT_LE(credit, 0.9) << name;
  }
  for (const auto& [name, term] : part.at("terms").items()) {
    weight += term.at("weight").get<double>();
    earned += term.at("weight").get<double>() * term.at("credit").get<double>();
  }
  const double score = part.at("score").get<double>(), max_score = part.at("max_score").get<double>();
  EXPECT_GT(score, all.at("score").get<double>());
  EXPECT_GT(score, 0.0);
  EXPECT_LT(score, max_score);
  // The score follows from the terms' credits, as the report gives them.
  EXPECT_NEAR(score, max_score * earned / weight, 0.005);

  // The terminal says what each wrong term still earns; Gradescope's tests add up to the score.
  EXPECT_NE(partial.output.find("diffuse   wrong  (earns 0."), std::string::npos) << partial.output;
  EXPECT_EQ(shipped.output.find("(earns"), std::string::npos) << shipped.output;
  const nlohmann::json gradescope = read_json(folder.path() / "results.json");
  EXPECT_NEAR(gradescope.at("score").get<double>(), score, 0.011);
}

}  // namespace
}  // namespace grader::testing
