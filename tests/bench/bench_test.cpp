// `grader bench`: it measures every stage, runs its baselines, and its sweep tells an absurd
// setting from one that loses nothing. Behaviour only: no assertion on how fast anything is.
#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../e2e/command.h"
#include "bench/child.h"
#include "bench/sweep.h"
#include "support/temp_folder.h"

namespace {

namespace fs = std::filesystem;
using grader::testing::read_json;
using grader::testing::run_grader;

const std::string kMini = std::string(GRADER_SOURCE_DIR) + "/tests/data/tasks/phong-mini";

class BenchTest : public grader::support::TempFolderTest {
 protected:
};

TEST_F(BenchTest, QuickRunMeasuresEveryStageAndPrintsTheRatios) {
  const fs::path out = dir_ / "bench.json";
  const auto result = run_grader("bench --quick phong --json " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("ours/bare"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("naive/ours"), std::string::npos);
  const nlohmann::json j = read_json(out);
  ASSERT_EQ(j["tasks"].size(), 1u);
  const nlohmann::json& task = j["tasks"][0];
  EXPECT_EQ(task["task"], "phong");
  // A check from nothing goes through every stage but diagnosis (the reference passes).
  for (const char* stage : {"context", "setup", "frontend", "compile", "first_draw", "draws", "readback",
                            "cache", "compare", "report", "total"}) {
    SCOPED_TRACE(stage);
    EXPECT_GT(task["stages"]["cold"][stage].get<double>(), 0.0);
    EXPECT_GT(task["stages"]["warm"][stage].get<double>(), 0.0);
  }
  // The corpus holds mistakes, so the steady state diagnoses too; it never opens a context.
  EXPECT_GT(task["stages"]["steady"]["diagnose"].get<double>(), 0.0);
  EXPECT_EQ(task["stages"]["steady"]["context"].get<double>(), 0.0);
  // A warm cache draws only the submission's renders.
  EXPECT_LT(task["stages"]["warm"]["renders"].get<double>(), task["stages"]["cold"]["renders"].get<double>());
  for (const char* ratio : {"ours_over_bare_per_submission", "ours_over_bare_single_check",
                            "naive_over_ours_check", "naive_over_ours_bulk"}) {
    SCOPED_TRACE(ratio);
    EXPECT_GT(task["ratios"][ratio].get<double>(), 0.0);
  }
  EXPECT_GT(task["check_latency"]["warm_cache"]["median_ms"].get<double>(), 0.0);
  EXPECT_EQ(task["check_latency"]["warm_cache"]["not_pass"], 0);
  EXPECT_GE(task["bulk"]["submissions"].get<int>(), 6);
  EXPECT_GT(task["bulk"]["per_second"].get<double>(), 0.0);
  EXPECT_GT(task["bulk"]["peak_rss_mb_per_worker"].get<double>(), 0.0);
  EXPECT_EQ(task["naive"]["failures"], 0);
  EXPECT_EQ(j["targets"].size(), 5u);
}

TEST_F(BenchTest, AnAbsurdResolutionMissesMistakesAndTheTasksOwnMissesNone) {
  // The mini task has two setups: the phong samples are not its business, its mistake library is.
  const fs::path out = dir_ / "sweep.json";
  fs::create_directories(dir_ / "no-samples");
  const auto result =
      run_grader("bench " + kMini + " --sweep-only --sweep resolution --resolutions 4 --samples " +
                 (dir_ / "no-samples").string() + " --json " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json j = read_json(out);
  ASSERT_EQ(j["sweep"].size(), 1u);
  const nlohmann::json& points = j["sweep"][0]["points"];
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0]["axis"], "default");
  EXPECT_EQ(points[0]["mistakes_missed"], 0) << points[0].dump(2);
  EXPECT_EQ(points[0]["correct_failed"], 0) << points[0].dump(2);
  EXPECT_TRUE(points[0]["loses_nothing"].get<bool>());
  EXPECT_EQ(points[1]["value"], "4 px");
  EXPECT_GT(points[1]["mistakes_missed"].get<int>(), 0) << points[1].dump(2);
  EXPECT_FALSE(points[1]["loses_nothing"].get<bool>());
  EXPECT_EQ(j["sweep"][0]["fastest_lossless"]["axis"], "default");
}

// `--mutate` times `grader mutate` from outside, with one worker and with two, and takes the
// mutants' count and the rounds' times from its JSON.
TEST_F(BenchTest, MutateTimesEveryRoundWithOneWorkerAndWithSeveral) {
  const fs::path out = dir_ / "mutate.json";
  const auto result =
      run_grader("bench " + kMini + " --sweep-only --mutate --quick --workers 2 --json " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("`grader mutate`"), std::string::npos) << result.output;
  const nlohmann::json j = read_json(out);
  ASSERT_EQ(j["mutate"].size(), 1u);
  const nlohmann::json& m = j["mutate"][0];
  EXPECT_GT(m["mutants"].get<int>(), 10) << m.dump(2);
  EXPECT_GT(m["killed"].get<int>(), 0);
  EXPECT_GT(m["cold_cache"]["seconds"].get<double>(), 0.0);
  ASSERT_EQ(m["warm_cache"].size(), 2u);
  EXPECT_EQ(m["warm_cache"][0]["workers"], 1);
  EXPECT_EQ(m["warm_cache"][1]["workers"], 2);
  for (const nlohmann::json& point : m["warm_cache"]) {
    EXPECT_GT(point["median_s"].get<double>(), 0.0);
    EXPECT_GT(point["mutants_per_second"].get<double>(), 0.0);
    EXPECT_GT(point["median_round_s"]["task"].get<double>(), 0.0);
  }
  EXPECT_EQ(j["tasks"].size(), 0u);  // --sweep-only: no check, bulk or baselines
  EXPECT_EQ(run_grader("bench phong --mutate --mutate-runs -1").exit_code, 2);
}

// `--distinct`: a class of different programs (the samples, each copy made distinct), Mesa's
// shader cache off, graded from outside, and the stage table of a session that sees each new.
TEST_F(BenchTest, DistinctGradesAClassOfDifferentProgramsWithTheStageTable) {
  const fs::path out = dir_ / "distinct.json";
  const auto result =
      run_grader("bench phong --sweep-only --distinct --quick --workers 2 --json " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("distinct programs, Mesa's shader cache off"), std::string::npos)
      << result.output;
  const nlohmann::json j = read_json(out);
  ASSERT_EQ(j["distinct"].size(), 1u);
  const nlohmann::json& d = j["distinct"][0];
  EXPECT_GE(d["grade"]["submissions"].get<int>(), 6);
  EXPECT_GT(d["grade"]["per_second"].get<double>(), 0.0);
  // Each program new to the session: every one compiles and draws for the first time.
  EXPECT_GT(d["stages_per_submission"]["first_draw"].get<double>(), 0.0);
  EXPECT_GT(d["stages_per_submission"]["compile"].get<double>(), 0.0);
}

// How the time to grade grows with the class: classes of each size graded and timed, a line fitted
// through them to 2000 students, and the curve drawn where --plots asks.
TEST_F(BenchTest, ScalingTimesClassesOfEachSizeAndDrawsTheCurve) {
  const fs::path out = dir_ / "scaling.json";
  const fs::path plots = dir_ / "plots";
  const auto result = run_grader("bench phong --sweep-only --scaling --class-sizes 2,4 --workers 2 --plots " +
                                 plots.string() + " --json " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("time to grade a class of distinct programs"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("2000 students:"), std::string::npos) << result.output;
  const nlohmann::json j = read_json(out);
  ASSERT_EQ(j["scaling"].size(), 1u);
  const nlohmann::json& s = j["scaling"][0];
  ASSERT_EQ(s["classes"].size(), 2u);
  EXPECT_EQ(s["classes"][0]["students"], 2);
  EXPECT_EQ(s["classes"][1]["students"], 4);
  EXPECT_GT(s["classes"][1]["seconds"].get<double>(), 0.0);
  ASSERT_TRUE(s.contains("fit")) << s.dump();
  EXPECT_TRUE(fs::exists(plots / "phong-class-size.svg"));
  EXPECT_NE(result.output.find("phong-class-size.svg"), std::string::npos);
  // A size alone draws no line: refused before anything runs.
  const auto one = run_grader("bench phong --sweep-only --scaling --class-sizes 5");
  EXPECT_EQ(one.exit_code, 2) << one.output;
  EXPECT_NE(one.output.find("two sizes or more"), std::string::npos) << one.output;
  const auto bad = run_grader("bench phong --scaling --class-sizes 5,x");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad class size 'x'"), std::string::npos) << bad.output;
}

// An instructor's own class: grade, the loop of `grader check` and the bare minimum over the same
// students in one run, the stage table, and the slowest students by name (a student who does not
// compile costs next to nothing, so is last).
TEST_F(BenchTest, AClassOfOnesOwnIsTimedAsGradedBesideTheCheckLoopAndTheBareMinimum) {
  const fs::path samples = fs::path(GRADER_SOURCE_DIR) / "submissions/phong";
  const fs::path root = dir_ / "my class";
  fs::create_directories(root);
  for (const char* student : {"correct-clamp", "compile-error-typo", "mistake-half-lambert"})
    fs::copy(samples / student, root / student, fs::copy_options::recursive);
  const fs::path out = dir_ / "class.json";
  const auto result = run_grader("bench phong --class '" + root.string() + "' --quick --workers 2 --json " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("xargs -P 2 of `grader check --quiet`"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("slowest students"), std::string::npos);
  const nlohmann::json j = read_json(out);
  const nlohmann::json& c = j["class"];
  EXPECT_EQ(c["students"], 3);
  EXPECT_EQ(c["grade"]["submissions"], 3);
  EXPECT_GT(c["grade"]["seconds"].get<double>(), 0.0);
  EXPECT_GT(c["check_loop"]["seconds"].get<double>(), 0.0);
  EXPECT_EQ(c["check_loop"]["workers"], 2);
  EXPECT_GT(c["ours_over_bare"].get<double>(), 0.0);
  EXPECT_GT(c["stages_per_student"]["first_draw"].get<double>(), 0.0) << "each program new to the session";
  ASSERT_EQ(c["slowest"].size(), 3u);
  EXPECT_EQ(c["slowest"][2]["student"], "compile-error-typo") << c["slowest"].dump(2);
  double shares = 0;
  for (const auto& s : c["slowest"]) shares += s["share"].get<double>();
  EXPECT_NEAR(shares, 1.0, 1e-9);
  EXPECT_FALSE(j.contains("tasks") && !j["tasks"].empty()) << "--class runs nothing else";
  // What a person can get wrong: no such folder, and a class with no task or two.
  EXPECT_EQ(run_grader("bench phong --class " + (dir_ / "nowhere").string()).exit_code, 2);
  EXPECT_NE(run_grader("bench phong --class " + (dir_ / "nowhere").string()).output.find("does not exist"),
            std::string::npos);
  const auto two = run_grader("bench phong blinn --class '" + root.string() + "'");
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_NE(two.output.find("exactly one task"), std::string::npos) << two.output;
}

TEST_F(BenchTest, MistakesOfAPersonAreUsageErrors) {
  for (const std::string arguments :
       {"bench no-such-task", "bench phong --sweep bogus", "bench phong --sweep resolution --resolutions 0",
        "bench phong --sweep resolution --resolutions abc", "bench phong --sweep threads --threads -1",
        "bench phong --sweep backend --backends vulkan", "bench phong --class . --plots out",
        "bench phong --class-sizes 10,20", "bench phong --scaling --class-sizes 0,10"}) {
    SCOPED_TRACE(arguments);
    const auto result = run_grader(arguments);
    EXPECT_EQ(result.exit_code, 2) << result.output;
    EXPECT_FALSE(result.output.empty());
  }
  EXPECT_NE(run_grader("bench no-such-task").output.find("no such task"), std::string::npos);
}

TEST(BenchLists, WholeNumbersAreReadAsStoiReadsThem) {
  grader::bench::BenchOptions options;
  ASSERT_TRUE(grader::bench::parse_lists(options, "all", "32, +64,-1", "egl,softpipe", "1"));
  EXPECT_EQ(options.sweep.size(), std::size(grader::bench::kSweepAxes));
  EXPECT_EQ(options.resolutions, (std::vector<int>{32, 64, -1}));
  EXPECT_EQ(options.backends, (std::vector<std::string>{"egl", "softpipe"}));
  EXPECT_EQ(options.threads, (std::vector<int>{1}));
  for (const char* bad : {"abc", "12x", "+-3", "99999999999", "4 ", " "}) {
    SCOPED_TRACE(bad);
    grader::bench::BenchOptions again;
    const grader::Result<void> parsed = grader::bench::parse_lists(again, "none", bad, "", "");
    ASSERT_FALSE(parsed);
    EXPECT_EQ(grader::format_problem(parsed.error()),
              std::string("bad resolution '") + bad + "' (a whole number)");
  }
  grader::bench::BenchOptions threads;
  const grader::Result<void> parsed = grader::bench::parse_lists(threads, "", "", "", "2,x");
  ASSERT_FALSE(parsed);
  EXPECT_EQ(parsed.error().message, "bad thread count 'x' (a whole number)");
}

TEST(BenchLists, ValidateSaysWhatIsWrongInTheCommandLinesWords) {
  grader::bench::BenchOptions options;
  options.sweep = {"colour"};
  grader::Result<void> valid = grader::bench::validate(options);
  ASSERT_FALSE(valid);
  EXPECT_EQ(grader::format_problem(valid.error()),
            "unknown sweep axis 'colour' (choose resolution, scenes, backend, threads or all)");
  options.sweep.clear();
  options.resolutions = {5000};
  valid = grader::bench::validate(options);
  ASSERT_FALSE(valid);
  EXPECT_EQ(valid.error().message, "bad resolution 5000 (1 to 4096 pixels)");
  options.resolutions.clear();
  options.workers = -1;
  valid = grader::bench::validate(options);
  ASSERT_FALSE(valid);
  EXPECT_EQ(valid.error().message, "counts must not be negative");
  options.workers = 0;
  EXPECT_TRUE(grader::bench::validate(options));
}

TEST(BenchChild, AProblemComesBackWithItsPlaceAndALibrarysExceptionAsAProblem) {
  const auto problem = grader::bench::in_child([]() -> grader::Result<nlohmann::json> {
    return grader::fail(grader::SourceLoc{"task.toml", 3, 7}, "no such light");
  });
  ASSERT_FALSE(problem);
  EXPECT_EQ(grader::format_problem(problem.error()), "task.toml:3:7: no such light");
  const auto thrown = grader::bench::in_child([]() -> grader::Result<nlohmann::json> {
    return nlohmann::json::array().at(3);  // nlohmann::json throws out_of_range
  });
  ASSERT_FALSE(thrown);
  EXPECT_TRUE(thrown.error().where.file.empty());
  EXPECT_NE(thrown.error().message.find("out of range"), std::string::npos) << thrown.error().message;
  const auto fine = grader::bench::in_child([]() -> grader::Result<nlohmann::json> {
    return nlohmann::json{{"a", 1}};
  });
  ASSERT_TRUE(fine) << fine.error().message;
  EXPECT_EQ((*fine)["a"], 1);
}

TEST(BenchSceneSet, TheSmallestSetDetectsEveryMistakeOnce) {
  const std::vector<std::string> setups = {"a/key", "a/back", "b/key", "c/key"};
  // a/key and b/key each detect something only they detect; c/key detects what a/back does.
  const std::vector<std::vector<std::string>> detected_by = {
      {"a/key"}, {"b/key", "a/back"}, {"b/key"}, {}, {"a/back", "c/key", "a/key"}};
  EXPECT_EQ(grader::bench::smallest_detecting_set(setups, detected_by),
            (std::vector<std::string>{"a/key", "b/key"}));
}

}  // namespace
