// Every sample submission of every task, checked through `grader serve` (one server offering
// every task, two workers): the verdict, the wrong terms and the mistakes named are those its
// expect.toml gives, which `check` is held to (tests/e2e/samples_test.cpp).
#ifdef GRADER_HAVE_CURL
#include <filesystem>

#include <gtest/gtest.h>

#include "checks/samples.h"
#include "support/serve_client.h"
#include "support/temp_folder.h"

namespace grader::testing {
namespace {

class ServeSamplesTest : public support::TempFolderTest {};

TEST_F(ServeSamplesTest, EverySampleOfEveryTaskGetsTheVerdictTheWrongTermsAndTheMistakesCheckGives) {
  support::ServeProcess server({"--workers", "2", "--rate", "0"}, (dir_ / "serve.log").string());
  ASSERT_TRUE(server.wait_ready()) << server.log();
  auto samples = runner::find_samples(std::string(GRADER_SOURCE_DIR) + "/submissions");
  ASSERT_TRUE(samples) << format_problem(samples.error());
  ASSERT_GE(samples->size(), 200u);
  const nlohmann::json tasks = support::get(server.url("/api/tasks")).json();
  std::map<std::string, nlohmann::json> names;  // each task's file names, per stage
  for (const auto& t : tasks) names[t["name"]] = t;
  namespace fs = std::filesystem;
  for (const runner::Sample& s : *samples) {
    ASSERT_TRUE(names.contains(s.task)) << "the server does not offer " << s.task;
    // Each stage's file as the sample names it (any of the names the task takes); a file the
    // sample lacks is a field not sent.
    std::vector<support::Part> parts;
    for (const char* stage : {"vertex", "fragment"})
      for (const auto& name : names[s.task][stage])
        if (fs::exists(fs::path(s.folder) / name.get<std::string>())) {
          const std::string file = name;
          parts.push_back({stage, file, support::file_text(s.folder + "/" + file)});
          break;
        }
    const support::Answer a = support::post(server.url("/api/check/" + s.task), parts);
    if (s.verdict == Verdict::missing_file) {
      // `check` says the file is missing; the server, that its field is.
      EXPECT_EQ(a.status, 400) << s.task << "/" << s.name << ": " << a.body;
      EXPECT_NE(a.json().value("error", "").find("is missing"), std::string::npos) << a.body;
      continue;
    }
    ASSERT_EQ(a.status, 200) << s.task << "/" << s.name << ": " << a.body;
    const nlohmann::json report = a.json();
    EXPECT_EQ(report["verdict"], verdict_name(s.verdict)) << s.task << "/" << s.name;
    std::set<std::string> wrong, expected;
    for (const auto& [term, value] : report["terms"].items())
      if (value["status"] == "wrong") wrong.insert(term);
    for (spec::Term t : s.wrong) expected.insert(spec::term_name(t));
    EXPECT_EQ(wrong, expected) << s.task << "/" << s.name;
    if (s.codes) {
      std::set<std::string> codes;
      for (const auto& f : report["findings"])
        if (f["severity"] == "error" && f.contains("code")) codes.insert(f["code"].get<std::string>());
      EXPECT_EQ(codes, *s.codes) << s.task << "/" << s.name;
    }
    EXPECT_EQ(report["task"], s.task);
  }
}

}  // namespace
}  // namespace grader::testing
#endif
