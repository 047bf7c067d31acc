// End to end: the page `grader serve` answers for an upload, a real failing sample graded by a
// session with its images kept in memory (report::MemoryFiles): the page `check --out DIR`
// writes as DIR/report.html, but one string with every picture and pixels script inline, and
// made without writing a file.
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "grader/grader.h"
#include "report/html.h"
#include "report/images.h"
#include "report/json.h"
#include "report/markup.h"
#include "session/session.h"
#include "support/files.h"
#include "support/temp_folder.h"

namespace grader {
namespace {

namespace fs = std::filesystem;

// Two wrong terms: the findings show both terms alone and the whole picture, with the readout.
constexpr const char* kSample = "submissions/phong/mistake-two-ambient-uses-kd-and-shininess-hardcoded";

fs::path sample_folder() { return fs::path(GRADER_SOURCE_DIR) / kSample; }

std::unique_ptr<runner::Session> open_session(const spec::Task& task, CheckOptions::Images images) {
  CheckOptions options;  // as `check --out` grades (no render cache: nothing kept on disk)
  options.images = images;
  auto session = runner::Session::open(task, options);
  EXPECT_TRUE(session.has_value()) << (session ? "" : format_problem(session.error()));
  return session ? std::move(*session) : nullptr;
}

// RFC 4648 base64, padded; nullopt at a byte outside its alphabet.
std::optional<std::string> from_base64(const std::string& text) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned value = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const std::size_t at = alphabet.find(c);
    if (at == std::string::npos) return std::nullopt;
    value = (value << 6 | static_cast<unsigned>(at)) & 0xFFFFFFu;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((value >> bits) & 0xFFu);
    }
  }
  return out;
}

// The report as JSON without what differs between two gradings of the same files (the time).
std::string judged_part(const Report& report) {
  nlohmann::json json = report::to_json(report);
  json.erase("timing");
  return json.dump(1);
}

// Where two texts first differ, for a failure's message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::size_t at = 0;
  while (at < a.size() && at < b.size() && a[at] == b[at]) ++at;
  const std::size_t from = at > 80 ? at - 80 : 0;
  return "at byte " + std::to_string(at) + ":\n" + a.substr(from, 200) + "\n---\n" + b.substr(from, 200);
}

TEST(InlinePage, IsTheFolderPageWithEachFileInPlaceOfItsPath) {
  auto task = load_task("phong");
  ASSERT_TRUE(task.has_value());
  const auto session = open_session(*task, CheckOptions::Images::all);
  ASSERT_NE(session, nullptr);
  const grader::support::ScopedTestFolder out;
  const Submission submission{sample_folder().string(), "", ""};
  const Report in_folder = session->check(submission, out.path().string());
  const std::string folder_page = report::submission_html(in_folder);  // DIR/report.html of check --out
  report::MemoryFiles memory;
  const Report in_memory = session->check(submission, memory);
  const std::string page = report::submission_html(in_memory, memory);
  ASSERT_EQ(in_memory.verdict, Verdict::fail);

  // The same choice of setups, passes and readouts, and the same files, byte for byte.
  EXPECT_EQ(judged_part(in_memory), judged_part(in_folder));
  const std::map<std::string, std::string> folder_files = support::files_under(out.path());
  std::vector<std::string> folder_paths, memory_paths;
  for (const auto& [path, bytes] : folder_files) folder_paths.push_back(path);
  for (const auto& [path, bytes] : memory.files()) memory_paths.push_back(path);
  EXPECT_EQ(memory_paths, folder_paths);
  for (const auto& [path, bytes] : memory.files())
    EXPECT_TRUE(folder_files.count(path) && folder_files.at(path) == bytes)
        << path << " differs from the file";

  // No picture or script is named by a path: every src and href is a PNG's data URI, whose
  // bytes are a PNG file's.
  const std::regex reference("(src|href)=\"([^\"]*)\"");
  int pictures = 0;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), reference); it != std::sregex_iterator();
       ++it) {
    const std::string url = (*it)[2];
    const std::string prefix = "data:image/png;base64,";
    ASSERT_EQ(url.rfind(prefix, 0), 0u) << (*it)[0] << " names a file";
    const std::optional<std::string> png = from_base64(url.substr(prefix.size()));
    ASSERT_TRUE(png.has_value()) << "not base64: " << url.substr(0, 80);
    EXPECT_EQ(png->rfind("\x89PNG\r\n\x1a\n", 0), 0u) << "not a PNG: " << url.substr(0, 80);
    ++pictures;
  }
  EXPECT_GT(pictures, 10);
  EXPECT_EQ(page.find("<script src="), std::string::npos);
  EXPECT_EQ(page.find("_pixels.js"), std::string::npos);
  EXPECT_EQ(page.find(".png\""), std::string::npos);

  // The readout's pixels scripts inline, one for each pass whose pixels a finding reads out.
  const auto readouts = report::readout_passes(in_memory.findings);
  ASSERT_GE(readouts.size(), 3u) << "the whole picture and both terms alone";
  std::size_t inline_scripts = 0;
  for (std::size_t at = 0; (at = page.find("<script>(window.graderPixels", at)) != std::string::npos; ++at)
    ++inline_scripts;
  EXPECT_EQ(inline_scripts, readouts.size());
  for (const auto& [setup, pass] : readouts) {
    const std::string* script = memory.find(report::pixel_data_path(setup, pass));
    ASSERT_NE(script, nullptr) << report::pixel_data_path(setup, pass);
    EXPECT_NE(page.find("<script>" + *script + "</script>"), std::string::npos)
        << "as it is: it holds no \"</\"";
  }

  // Otherwise the same page: the folder's page with each file's path replaced by the file.
  std::string expected = folder_page;
  auto replace_all = [&](const std::string& from, const std::string& to) {
    std::size_t replaced = 0;
    for (std::size_t at = 0; (at = expected.find(from, at)) != std::string::npos; at += to.size(), ++replaced)
      expected.replace(at, from.size(), to);
    return replaced;
  };
  for (const auto& [path, bytes] : memory.files()) {
    const std::size_t replaced =
        path.ends_with(".png")
            ? replace_all("\"" + path + "\"", "\"" + report::png_data_uri(bytes) + "\"")
            : replace_all("<script src=\"" + path + "\"></script>", "<script>" + bytes + "</script>");
    if (path.ends_with("_pixels.js")) {
      EXPECT_EQ(replaced, 1u) << path;
    }
  }
  EXPECT_TRUE(page == expected) << first_difference(page, expected);
}

// Run with the current folder and the temporary folder (TMPDIR) an empty folder of its own:
// it is still empty afterwards.
TEST(InlinePage, AnUploadsPageIsMadeWithoutWritingAFile) {
  auto task = load_task("phong");
  ASSERT_TRUE(task.has_value());
  // The images the HTML shows, as `grade` and `serve` write them.
  const auto session = open_session(*task, CheckOptions::Images::shown);
  ASSERT_NE(session, nullptr);
  Submission upload;
  upload.files = std::array<InMemoryFile, 2>{
      InMemoryFile{task->vertex_file, support::read_file(sample_folder() / task->vertex_file)},
      InMemoryFile{task->fragment_file, support::read_file(sample_folder() / task->fragment_file)}};
  const grader::support::ScopedTestFolder empty;
  const fs::path was_here = fs::current_path();
  const char* tmpdir = std::getenv("TMPDIR");
  const std::optional<std::string> old_tmpdir = tmpdir ? std::optional<std::string>(tmpdir) : std::nullopt;
  fs::current_path(empty.path());
  setenv("TMPDIR", empty.path().c_str(), 1);
  const runner::Session::Page page = session->check_page(upload);
  fs::current_path(was_here);
  if (old_tmpdir)
    setenv("TMPDIR", old_tmpdir->c_str(), 1);
  else
    unsetenv("TMPDIR");

  EXPECT_EQ(std::distance(fs::recursive_directory_iterator(empty.path()), fs::recursive_directory_iterator()),
            0)
      << "something was written in the current or the temporary folder";
  EXPECT_EQ(page.report.verdict, Verdict::fail);
  ASSERT_FALSE(page.report.imaged_setups.empty());
  EXPECT_NE(page.html.find("src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos);
  EXPECT_NE(page.html.find("<script>(window.graderPixels"), std::string::npos);
  EXPECT_EQ(page.html.find("<script src="), std::string::npos);
  for (const Finding& f : page.report.findings)
    EXPECT_FALSE(f.code == FindingCode{Rule::output_images}) << f.message;
}

}  // namespace
}  // namespace grader
