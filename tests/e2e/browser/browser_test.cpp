// The HTML reports in a real browser: headless Chromium (Debian's `chromium`, installed by
// scripts/setup-deps --for-tests) opens the report of a submission with a wrong specular term
// and the class index of a small class. No console errors, every image loads, the swap control
// swaps, the index sorts and links every student. A harness page beside the report loads it in
// a frame and writes what it found into its own DOM, which Chromium prints (--dump-dom).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "e2e/command.h"
#include "support/temp_folder.h"

namespace grader::testing {
namespace {

namespace fs = std::filesystem;

std::string find_chromium() {
  if (const char* env = std::getenv("CHROMIUM")) return env;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"}) {
    std::size_t start = 0;
    while (start <= dirs.size()) {
      const std::size_t end = std::min(dirs.find(':', start), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      start = end + 1;
    }
  }
  return "";
}

struct BrowserRun {
  nlohmann::json result;             // what the harness wrote
  std::vector<std::string> console;  // console messages of the pages under test
  std::string output;
};

// Opens `page` (beside `harness_script`'s page) in a frame of a harness page and returns what
// the script found. The script sees `page` as `d` (its document) and `w` (its window) and
// fills `out`.
BrowserRun open_in_browser(const fs::path& page, const std::string& harness_script, const fs::path& scratch) {
  BrowserRun run;
  const fs::path harness = page.parent_path() / "harness-under-test.html";
  std::ofstream(harness) << "<!doctype html><html><body><pre id=\"result\">{}</pre>"
                         << "<iframe id=\"page\" width=\"1200\" height=\"900\" src=\""
                         << page.filename().string() << "\"></iframe><script>\n"
                         << "const frame = document.getElementById('page');\n"
                         << "frame.addEventListener('load', () => {\n"
                         << "  const d = frame.contentDocument, w = frame.contentWindow, out = {};\n"
                         << "  try {\n"
                         << harness_script << "\n  } catch (e) { out.harness_error = String(e); }\n"
                         << "  document.getElementById('result').textContent = JSON.stringify(out);\n"
                         << "});\n</script></body></html>\n";
  const std::string chromium = find_chromium();
  EXPECT_FALSE(chromium.empty())
      << "Chromium is needed for this test: scripts/setup-deps --for-tests installs it";
  if (chromium.empty()) return run;
  const std::string command =
      "timeout 120 '" + chromium +
      "' --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update"
      " --disable-sync --disable-quic --disable-dev-shm-usage --no-first-run --no-default-browser-check "
      "--allow-file-access-from-files"
      " --enable-logging=stderr --v=0 --virtual-time-budget=10000 --user-data-dir='" +
      (scratch / "profile").string() + "' --dump-dom 'file://" + fs::absolute(harness).string() + "' 2>'" +
      (scratch / "chromium.log").string() + "'";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  std::string dom;
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) dom.append(buffer, n);
  pclose(pipe);
  run.output = dom;
  std::smatch match;
  if (std::regex_search(dom, match, std::regex("<pre id=\"result\">([^<]*)</pre>"))) {
    std::string text = match[1];
    for (auto [from, to] : {std::pair<std::string, std::string>{"&quot;", "\""},
                            {"&lt;", "<"},
                            {"&gt;", ">"},
                            {"&amp;", "&"}}) {
      for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    }
    run.result = nlohmann::json::parse(text, nullptr, false);
  }
  // Console messages of the page under test (Chromium logs them as INFO:CONSOLE lines).
  std::ifstream log(scratch / "chromium.log");
  for (std::string line; std::getline(log, line);)
    if (line.find(":CONSOLE") != std::string::npos &&
        line.find(page.filename().string()) != std::string::npos)
      run.console.push_back(line);
  fs::remove(harness);
  return run;
}

// Every image of the page, and the ones that did not load.
constexpr const char* kImages = R"js(
  const images = [...d.images];
  out.images = images.length;
  out.broken = images.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute('src'));
  out.remote = [...d.querySelectorAll('[src],[href]')].map(e => e.getAttribute('src') || e.getAttribute('href'))
                   .filter(u => /^[a-z]+:\/\//i.test(u));
)js";

// What an accessibility check of the page finds (none of them expected): not exactly one h1,
// a heading that skips a level, a picture without words, a control without a name or that the
// keyboard cannot reach, a table header without scope.
constexpr const char* kAccessibility = R"js(
  const problems = [];
  const headings = [...d.querySelectorAll('h1, h2, h3, h4, h5, h6')];
  if (d.querySelectorAll('h1').length !== 1) problems.push('h1 count ' + d.querySelectorAll('h1').length);
  let level = 0;
  for (const h of headings) {
    const l = Number(h.tagName[1]);
    if (l > level + 1) problems.push('heading skips from h' + level + ' to ' + h.tagName + ': ' + h.textContent.slice(0, 60));
    level = l;
  }
  for (const i of d.images)
    if (!(i.getAttribute('alt') || '').trim()) problems.push('image without alt: ' + i.getAttribute('src'));
  for (const b of d.querySelectorAll('button, a[href]')) {
    if (!b.textContent.trim() && !b.getAttribute('aria-label')) problems.push('control without a name');
    if (b.tabIndex < 0) problems.push('control the keyboard cannot reach: ' + b.textContent.slice(0, 40));
  }
  for (const e of d.querySelectorAll('[onclick]'))
    if (!['BUTTON', 'A', 'INPUT'].includes(e.tagName)) problems.push('clickable ' + e.tagName + ' that is no control');
  if (!d.documentElement.getAttribute('lang')) problems.push('no lang on html');
  out.accessibility = problems;
)js";

class BrowserTest : public grader::support::TempFolderTest {
 protected:
  void SetUp() override {
    grader::support::TempFolderTest::SetUp();
    fs::create_directories(dir_ / "scratch");
  }
};

TEST_F(BrowserTest, AWrongSpecularTermShowsWhereTheHighlightShouldBeAndWhereItIs) {
  const std::string sample =
      (fs::path(GRADER_SOURCE_DIR) / "submissions/phong/mistake-reflect-wrong-sign").string();
  const fs::path out = dir_ / "report";
  CommandResult r = run_grader("check phong '" + sample + "' --out '" + out.string() + "' --quiet");
  ASSERT_EQ(r.exit_code, 1) << r.output;
  const BrowserRun run = open_in_browser(out / "report.html", std::string(kImages) + kAccessibility + R"js(
  out.verdict = d.querySelector('header.banner').dataset.verdict;
  const finding = d.querySelector('article.finding');
  out.code = finding.dataset.code;
  out.heading = finding.querySelector('h3').textContent;
  out.hint = finding.querySelector('.hint').textContent;
  out.rows = [...finding.querySelectorAll('.row')].map(r => r.dataset.pass);
  out.row_images = [...finding.querySelectorAll('.row img')].map(i => i.getAttribute('src'));
  // The swap control: the student's picture, then the reference in its place, then the student's.
  const button = finding.querySelector('button.swap');
  const reference = button.closest('figure').querySelector('img.ref');
  out.before = w.getComputedStyle(reference).visibility;
  button.click();
  out.after = w.getComputedStyle(reference).visibility;
  out.pressed = button.getAttribute('aria-pressed');
  out.label = button.textContent;
  button.click();
  out.again = w.getComputedStyle(reference).visibility;
  out.figures = [...finding.querySelector('.row').querySelectorAll('figcaption')].map(f => f.textContent);
  // The highlight: bright in the reference's specular term alone, missing in the student's.
  const brightest = (img) => {
    const c = d.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const p = g.getImageData(0, 0, c.width, c.height).data;
    let m = 0;
    for (let i = 0; i < p.length; i += 4) m = Math.max(m, p[i], p[i + 1], p[i + 2]);
    return m;
  };
  const term = finding.querySelector('.row[data-pass=specular]');
  // The pixel under the pointer: on the ringed one (the finding's, 63, 83 of 128), the readout
  // gives the reference's, yours and the tolerance.
  const stack = term.querySelector('.stack');
  const box = stack.getBoundingClientRect();
  stack.dispatchEvent(new MouseEvent('mousemove', {bubbles: true,
      clientX: box.left + (63.5 / 128) * box.width, clientY: box.top + (83.5 / 128) * box.height}));
  out.readout = term.querySelector('.readout').textContent;
  out.reference_highlight = brightest(term.querySelector('img.ref'));
  out.submission_highlight = brightest(term.querySelector('img.sub'));
)js",
                                         dir_ / "scratch");
  const nlohmann::json& result = run.result;
  ASSERT_TRUE(result.is_object() && !result.empty()) << run.output;
  EXPECT_FALSE(result.contains("harness_error")) << result.dump(2);
  EXPECT_TRUE(run.console.empty()) << run.console.front();
  EXPECT_EQ(result["verdict"], "fail");
  EXPECT_EQ(result["code"], "specular.reflect_or_view_sign");
  EXPECT_NE(result["heading"].get<std::string>().find("Specular is wrong"), std::string::npos);
  EXPECT_NE(result["hint"].get<std::string>().find("reflect(-l, n)"), std::string::npos);
  EXPECT_EQ(result["rows"], nlohmann::json::array({"full", "specular"}));
  EXPECT_GT(result["images"].get<int>(), 16);
  EXPECT_EQ(result["broken"], nlohmann::json::array()) << result.dump(2);
  EXPECT_EQ(result["remote"], nlohmann::json::array());
  EXPECT_EQ(result["accessibility"], nlohmann::json::array()) << result["accessibility"].dump(2);
  EXPECT_EQ(result["before"], "hidden");
  EXPECT_EQ(result["after"], "visible");
  EXPECT_EQ(result["pressed"], "true");
  EXPECT_NE(result["label"].get<std::string>().find("Showing the reference"), std::string::npos);
  // The reference once, yours (with the control), the heat map: no picture twice.
  ASSERT_EQ(result["figures"].size(), 3u) << result.dump(2);
  EXPECT_EQ(result["figures"][0], "Reference");
  EXPECT_EQ(result["again"], "hidden");
  const std::string readout = result["readout"];
  EXPECT_EQ(readout.rfind("Pixel (63, 83) from the top left: reference (0.800, 0.800, 0.722), yours (0.000, "
                          "0.000, 0.000), tolerance 0.",
                          0),
            0u)
      << readout;
  EXPECT_GT(result["reference_highlight"].get<int>(), 60) << result.dump(2);
  EXPECT_LT(result["submission_highlight"].get<int>(), result["reference_highlight"].get<int>() / 4);
}

TEST_F(BrowserTest, TheClassIndexLinksEveryStudentAndSorts) {
  const fs::path root = dir_ / "class";
  const fs::path samples = fs::path(GRADER_SOURCE_DIR) / "submissions/phong";
  const std::vector<std::pair<std::string, std::string>> students = {
      {"reference", "alice"},
      {"mistake-diffuse-not-clamped", "<b>ob & chloé"},
      {"compile-error-typo", "dan"},
      {"mistake-reflect-wrong-sign", "erin"}};
  fs::create_directories(root);
  for (const auto& [from, to] : students) fs::copy(samples / from, root / to, fs::copy_options::recursive);
  const fs::path out = dir_ / "out";
  CommandResult r =
      run_grader("grade phong '" + root.string() + "' --out '" + out.string() + "' --workers 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const BrowserRun index = open_in_browser(out / "index.html", std::string(kImages) + kAccessibility + R"js(
  out.links = [...d.querySelectorAll('#students a')].map(a => a.getAttribute('href'));
  const column = (n) => [...d.querySelectorAll('#students tbody tr')].map(r => r.cells[n].dataset.value);
  const sort = (key) => d.querySelector('th[data-key=' + key + '] button').click();
  sort('score');
  out.ascending = column(2).map(Number);
  out.aria = d.querySelector('th[data-key=score]').getAttribute('aria-sort');
  sort('score');
  out.descending = column(2).map(Number);
  sort('verdict');
  out.verdicts = column(1);
  out.common = [...d.querySelectorAll('#common tbody tr')].length;
)js",
                                           dir_ / "scratch");
  const nlohmann::json& result = index.result;
  ASSERT_TRUE(result.is_object() && !result.empty()) << index.output;
  EXPECT_FALSE(result.contains("harness_error")) << result.dump(2);
  EXPECT_TRUE(index.console.empty()) << index.console.front();
  EXPECT_EQ(result["remote"], nlohmann::json::array());
  EXPECT_EQ(result["accessibility"], nlohmann::json::array()) << result["accessibility"].dump(2);
  ASSERT_EQ(result["links"].size(), 4u);
  // Each link leads to that student's report, whatever the folder's name.
  for (const auto& link : result["links"]) {
    std::string path = link.get<std::string>();
    std::string decoded;
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (path[i] == '%' && i + 2 < path.size()) {
        decoded += static_cast<char>(std::stoi(path.substr(i + 1, 2), nullptr, 16));
        i += 2;
      } else {
        decoded += path[i];
      }
    }
    EXPECT_TRUE(fs::exists(out / decoded)) << decoded;
  }
  EXPECT_EQ(result["ascending"], nlohmann::json::array({0, 6, 6, 10})) << result.dump(2);
  EXPECT_EQ(result["aria"], "ascending");
  EXPECT_EQ(result["descending"], nlohmann::json::array({10, 6, 6, 0}));
  EXPECT_EQ(result["verdicts"], nlohmann::json::array({"0-pass", "1-fail", "1-fail", "3-compile_error"}));
  EXPECT_EQ(result["common"], 2);

  // A student's report from `grade` holds the pictures of where the mistake shows most.
  const BrowserRun erin = open_in_browser(out / "erin" / "report.html", kImages, dir_ / "scratch");
  EXPECT_TRUE(erin.console.empty()) << erin.console.front();
  EXPECT_GE(erin.result["images"].get<int>(), 8) << erin.output;
  EXPECT_EQ(erin.result["broken"], nlohmann::json::array()) << erin.result.dump(2);
}

}  // namespace
}  // namespace grader::testing
