// End to end: every sample submission under submissions/ is graded through the public API and
// must get the verdict and the wrong terms its expect.toml states. The samples double as tests
// of the grader's judgment: a correct formulation that fails, or a mistake that passes, is a bug.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "checks/samples.h"
#include "grader/grader.h"
#include "report/json.h"
#include "session/session.h"

namespace grader::runner {
// How gtest names a sample in its output.
void PrintTo(const Sample& sample, std::ostream* os) { *os << sample.task << "/" << sample.name; }
}  // namespace grader::runner

namespace grader {
namespace {

namespace fs = std::filesystem;

using runner::Sample;

std::vector<Sample> samples() {
  auto found = runner::find_samples(std::string(GRADER_SOURCE_DIR) + "/submissions");
  EXPECT_TRUE(found.has_value()) << (found ? "" : format_problem(found.error()));
  return found ? *found : std::vector<Sample>{};
}

// One session per task, shared by its samples (as `grade` does).
runner::Session& session_for(const std::string& task_name) {
  static std::map<std::string, std::pair<spec::Task, std::unique_ptr<runner::Session>>> sessions;
  auto found = sessions.find(task_name);
  if (found == sessions.end()) {
    auto task = load_task(task_name);
    EXPECT_TRUE(task.has_value()) << (task ? "" : format_problem(task.error()));
    auto session = runner::Session::open(*task, CheckOptions{});
    EXPECT_TRUE(session.has_value()) << (session ? "" : session.error().message);
    found = sessions.emplace(task_name, std::make_pair(*task, std::move(*session))).first;
  }
  return *found->second.second;
}

class SampleTest : public ::testing::TestWithParam<Sample> {};

TEST_P(SampleTest, GetsItsLabelledVerdictAndWrongTerms) {
  const Sample& sample = GetParam();
  Report report = session_for(sample.task).check(Submission{sample.folder, "", ""});
  const nlohmann::json json = report::to_json(report);
  EXPECT_EQ(report.verdict, sample.verdict) << json.dump(2);
  const runner::SampleOutcome outcome = runner::compare_with_expectation(sample, report);
  const std::set<spec::Term>& wrong = outcome.got_wrong;
  EXPECT_EQ(wrong, sample.wrong) << json.dump(2);
  EXPECT_TRUE(outcome.matches);

  // Every wrong term is explained by an error finding on that term, with where and how much.
  for (spec::Term wrong_term : wrong) {
    const std::string term = spec::term_name(wrong_term);
    const auto finding = std::find_if(report.findings.begin(), report.findings.end(), [&](const Finding& f) {
      return f.term == wrong_term && f.severity == Severity::error;
    });
    ASSERT_NE(finding, report.findings.end()) << "no finding for " << term << "\n" << json.dump(2);
    EXPECT_FALSE(finding->message.empty());
    EXPECT_FALSE(finding->hint.empty());
    EXPECT_FALSE(finding->scene.empty());
    EXPECT_TRUE(finding->pixel.has_value());
    // Its code is the term's own ("diffuse.negative"), light that no uniform controls (which
    // the emission or ambient term answers for), or a library mistake's that matched.
    const std::string code = report::code_name(finding->code);
    if (finding->code == FindingCode{Rule::light_uncontrolled}) {
      EXPECT_TRUE(term == "ambient" || term == "emission") << term;
    } else if (const MistakeCode* mistake = explaining_mistake(*finding); mistake == nullptr) {
      EXPECT_EQ(code.rfind(term + ".", 0), 0u) << code;
    } else {
      EXPECT_EQ(code, mistake->code);
      EXPECT_GT(finding->agreement, 0.98);
    }
  }
  // A geometry mistake leaves the lighting untested rather than blaming it.
  if (wrong.contains(spec::Term::geometry)) {
    for (const TermReport& term : report.terms) {
      if (term.term != spec::Term::geometry) {
        EXPECT_EQ(term.status, TermStatus::untested);
      }
    }
  }
  if (sample.verdict == Verdict::compile_error) {
    ASSERT_FALSE(report.diagnostics.empty());
    EXPECT_GT(report.diagnostics.front().where.line, 0) << json.dump(2);
  }
  if (sample.verdict == Verdict::pass) {
    EXPECT_DOUBLE_EQ(report.score, report.max_score);
  } else {
    EXPECT_LT(report.score, report.max_score);
  }
}

std::string sample_name(const ::testing::TestParamInfo<Sample>& param_info) {
  std::string name = param_info.param.task + "_" + param_info.param.name;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Submissions, SampleTest, ::testing::ValuesIn(samples()), sample_name);

TEST(SampleCorpus, EachTaskHasReferenceCorrectVariantsMistakesAndACompileError) {
  std::map<std::string, std::map<std::string, int>> counts;
  std::map<std::string, std::set<std::string>> wrong_terms;
  for (const Sample& s : samples()) {
    counts[s.task][verdict_name(s.verdict)]++;
    for (spec::Term term : s.wrong) wrong_terms[s.task].insert(spec::term_name(term));
  }
  for (const char* task_name : {"headlight", "ambient", "diffuse", "phong", "point", "spot", "blinn",
                                "emission", "gouraud", "flat"}) {
    SCOPED_TRACE(task_name);
    EXPECT_GE(counts[task_name]["pass"], 3);  // the reference and two or more formulations
    EXPECT_GE(counts[task_name]["fail"], 6);
    EXPECT_GE(counts[task_name]["compile_error"], 1);
    auto task = load_task(task_name);
    ASSERT_TRUE(task.has_value());
    EXPECT_GE(task->mistakes.size(), 6u);               // and a mistake library
    for (const spec::JudgedTerm& judged : task->terms)  // every judged term is touched by a mistake
      EXPECT_TRUE(wrong_terms[task_name].contains(spec::term_name(judged.term)))
          << spec::term_name(judged.term);
  }
}

// A session judges each setup beside the next setup's draws (CheckOptions::parallel_judging);
// `grade` turns that off where its workers take every core. Both must give the same reports, to
// the last figure: every phong sample, and a submission whose diffuse and specular share NaN in
// every lit pixel (its setups wait for the blame over all setups, the path judged at the end).
TEST(SampleCorpus, JudgingBesideTheDrawsGivesTheSameReportsAsJudgingAfterThem) {
  auto task = load_task("phong");
  ASSERT_TRUE(task.has_value());
  CheckOptions beside, after;
  beside.parallel_judging = true;
  after.parallel_judging = false;
  auto with_thread = runner::Session::open(*task, beside);
  auto without = runner::Session::open(*task, after);
  ASSERT_TRUE(with_thread.has_value() && without.has_value());

  std::vector<std::string> folders;
  for (const Sample& s : samples())
    if (s.task == "phong") folders.push_back(s.folder);
  // The reference with its normal made NaN: normalize() of a zero vector.
  const fs::path nan_folder = fs::path(::testing::TempDir()) / "judging-beside-nan";
  fs::create_directories(nan_folder);
  const fs::path reference = fs::path(task->reference_dir);
  fs::copy_file(reference / task->vertex_file, nan_folder / task->vertex_file, fs::copy_options::overwrite_existing);
  {
    std::ifstream in(reference / task->fragment_file);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "vec3 n = normalize(vNormal);";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "vec3 n = normalize(vNormal * 0.0);");
    std::ofstream(nan_folder / task->fragment_file) << text;
  }
  folders.push_back(nan_folder.string());
  ASSERT_GE(folders.size(), 20u);

  auto without_timing = [](const Report& report) {
    nlohmann::json json = report::to_json(report);
    json.erase("timing");
    return json.dump(1);
  };
  bool saw_nan = false;
  for (const std::string& folder : folders) {
    SCOPED_TRACE(folder);
    const Report a = (*with_thread)->check(Submission{folder, "", ""});
    const Report b = (*without)->check(Submission{folder, "", ""});
    EXPECT_EQ(without_timing(a), without_timing(b));
    if (folder == nan_folder.string()) {
      EXPECT_EQ(a.verdict, Verdict::fail);
      saw_nan = without_timing(a).find("nan") != std::string::npos ||
                without_timing(a).find("NaN") != std::string::npos;
    }
  }
  EXPECT_TRUE(saw_nan) << "the NaN submission's report names no NaN";
}

// A submission handed over in memory (`grader serve`'s uploads) is judged as the same files in a
// folder are; its report names the files as they came, and a name a client chose is made safe.
TEST(SampleCorpus, ASubmissionInMemoryIsJudgedAsTheSameFilesInAFolder) {
  auto task = load_task("phong");
  ASSERT_TRUE(task.has_value());
  runner::Session& session = session_for("phong");
  auto read = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  auto judged_part = [](const Report& report) {
    nlohmann::json json = report::to_json(report);
    for (const char* key : {"timing", "submission", "reproduce"}) json.erase(key);
    return json.dump(1);
  };
  int compared = 0;
  for (const Sample& s : samples()) {
    if (s.task != "phong" || !fs::exists(fs::path(s.folder) / task->vertex_file) ||
        !fs::exists(fs::path(s.folder) / task->fragment_file))
      continue;
    SCOPED_TRACE(s.name);
    Submission uploaded;
    uploaded.files = std::array<InMemoryFile, 2>{
        InMemoryFile{task->vertex_file, read(fs::path(s.folder) / task->vertex_file)},
        InMemoryFile{task->fragment_file, read(fs::path(s.folder) / task->fragment_file)}};
    const Report from_memory = session.check(uploaded);
    const Report from_folder = session.check(Submission{s.folder, "", ""});
    EXPECT_EQ(judged_part(from_memory), judged_part(from_folder));
    EXPECT_EQ(from_memory.submission_files, (std::vector<std::string>{task->vertex_file, task->fragment_file}));
    ++compared;
  }
  EXPECT_GE(compared, 30);

  // Hostile names, and a file that cannot be a shader.
  const fs::path reference(task->reference_dir);
  Submission hostile;
  hostile.files = std::array<InMemoryFile, 2>{
      InMemoryFile{"C:\\hw\\my\nvert<b>.glsl", read(reference / task->vertex_file)},
      InMemoryFile{"frag.glsl", std::string("\x89PNG\r\n\x1a\n\0\0", 10)}};
  const Report refused = session.check(hostile);
  EXPECT_EQ(refused.verdict, Verdict::compile_error);
  ASSERT_FALSE(refused.diagnostics.empty());
  EXPECT_EQ(refused.diagnostics.back().where.file, "frag.glsl");
  EXPECT_NE(refused.diagnostics.back().message.find("not a text file"), std::string::npos);
  EXPECT_EQ(refused.submission_files, (std::vector<std::string>{"my_vert<b>.glsl", "frag.glsl"}));
  const std::string json = report::to_json(refused).dump();
  EXPECT_EQ(json.find("C:"), std::string::npos) << json;
}

}  // namespace
}  // namespace grader
