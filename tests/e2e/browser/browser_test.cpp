// The HTML reports in a real browser: headless Chromium (Debian's `chromium`, installed by
// scripts/setup-deps --for-tests) opens every kind of page the grader writes (a failing, a
// passing, a compile error's and a link error's report, a class index and a student's report) in a light
// and a dark colour scheme, runs axe-core on each (WCAG 2.1 A and AA and axe's best practices;
// the npm package that setup-deps --for-tests installs in tests/e2e/browser/node_modules) and
// fails on any violation. The pixel readout is driven by the mouse and by the keyboard; the
// pages are opened with scripts off too. A harness page beside the page under test loads it in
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

#include "e2e/browser/chromium.h"
#include "e2e/command.h"
#include "support/temp_folder.h"

namespace grader::testing {
namespace {

namespace fs = std::filesystem;

struct BrowserOptions {
  bool dark = false;     // prefers-color-scheme: dark (Chromium's --force-dark-mode)
  bool scripts = true;   // false: the frame is sandboxed without allow-scripts, as with JavaScript off
};

struct BrowserRun {
  nlohmann::json result;             // what the harness wrote
  std::vector<std::string> console;  // console messages of the pages under test
  std::string output;
};

// Opens `page` (beside `harness_script`'s page) in a frame of a harness page and returns what
// the script found. The script runs in an async function (it may await), sees `page` as `d`
// (its document) and `w` (its window), fills `out`, and has `until(test)` (waits until test()
// is true, at most 5 s) and `axe()` (loads axe-core into the page and resolves to its
// violations: id, impact, help, the first nodes and why; empty when there are none).
BrowserRun open_in_browser(const fs::path& page, const std::string& harness_script, const fs::path& scratch,
                           const BrowserOptions& options = {}) {
  BrowserRun run;
  const fs::path harness = page.parent_path() / "harness-under-test.html";
  std::ofstream(harness)
      << "<!doctype html><html><body><pre id=\"result\">{}</pre>"
      << "<iframe id=\"page\" width=\"1200\" height=\"900\"" << (options.scripts ? "" : " sandbox=\"allow-same-origin\"")
      << " src=\"" << page.filename().string() << "\"></iframe><script>\n"
      << "const frame = document.getElementById('page');\n"
      << "const until = async (test) => { for (let i = 0; i < 100 && !test(); ++i) await new Promise(r => setTimeout(r, 50)); return test(); };\n"
      << "frame.addEventListener('load', async () => {\n"
      << "  const d = frame.contentDocument, w = frame.contentWindow, out = {};\n"
      << "  const axe = async () => {\n"
      << "    await new Promise((ok, bad) => { const s = d.createElement('script'); s.src = 'file://"
      << fs::absolute(axe_core()).string() << "';\n"
      << "      s.onload = ok; s.onerror = () => bad(new Error('axe-core did not load: run scripts/setup-deps --for-tests'));\n"
      << "      d.head.appendChild(s); });\n"
      << "    return (" << kAxeViolations << ")(await w.axe.run(d, {" << kAxeRules << "}));\n"
      << "  };\n"
      << "  try {\n"
      << harness_script << "\n  } catch (e) { out.harness_error = String(e && e.stack || e); }\n"
      << "  document.getElementById('result').textContent = JSON.stringify(out);\n"
      << "});\n</script></body></html>\n";
  const std::string chromium = find_chromium();
  EXPECT_FALSE(chromium.empty()) << kNoChromium;
  if (chromium.empty()) return run;
  const std::string command =
      "timeout 120 '" + chromium +
      "' --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update"
      " --disable-sync --disable-quic --disable-dev-shm-usage --no-first-run --no-default-browser-check "
      "--allow-file-access-from-files"
      " --enable-logging=stderr --v=0 --virtual-time-budget=10000" +
      std::string(options.dark ? " --force-dark-mode" : "") + " --user-data-dir='" +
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
  // The swap control, a checkbox: the student's picture, then the reference in its place, then
  // the student's.
  const swap = finding.querySelector('input.swap');
  const reference = swap.closest('figure').querySelector('img.ref');
  out.before = w.getComputedStyle(reference).visibility;
  swap.click();
  out.after = w.getComputedStyle(reference).visibility;
  out.checked = swap.checked;
  out.label = swap.closest('label').textContent;
  swap.click();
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
  const readout = term.querySelector('.readout');
  out.unpacked = await until(() => readout.textContent.startsWith('Point at'));
  // The pixel under the pointer: on the ringed one (the finding's, 63, 83 of 128), the readout
  // gives the reference's, yours and the tolerance.
  const stacks = [...term.querySelectorAll('.stack')];
  const box = stacks[0].getBoundingClientRect();
  stacks[0].dispatchEvent(new MouseEvent('mousemove', {bubbles: true,
      clientX: box.left + (63.5 / 128) * box.width, clientY: box.top + (83.5 / 128) * box.height}));
  out.readout = readout.textContent;
  // By keyboard: each picture is a stop of the Tab key; focused, the cursor starts on the ringed
  // pixel, the arrow keys move it (Shift: 8 pixels), Home brings it back, the edges hold it, and
  // the page does not scroll under the keys. The readout is a live region the pictures name.
  out.tab_stops = stacks.map(e => e.tabIndex);
  out.labels = stacks.map(e => e.getAttribute('aria-label'));
  out.live = readout.getAttribute('aria-live');
  out.described = stacks.every(e => e.getAttribute('aria-describedby') === readout.id) && readout.id !== '';
  const yours = stacks[1];
  yours.focus();
  out.focused = d.activeElement === yours;
  const place = () => (readout.textContent.match(/^Pixel \((\d+), (\d+)\)/) || []).slice(1).map(Number);
  out.on_focus = place();
  out.on_focus_text = readout.textContent;
  const press = (key, shift) => yours.dispatchEvent(new KeyboardEvent('keydown',
      {key, shiftKey: !!shift, bubbles: true, cancelable: true}));
  out.scrolls = press('ArrowRight');
  out.right = place();
  press('ArrowDown', true);
  out.shift_down = place();
  for (let i = 0; i < 20; ++i) press('ArrowLeft', true);
  out.left_edge = place();
  press('Home');
  out.home = place();
  out.other_key = press('a');
  const cursors = [...term.querySelectorAll('.cursor')];
  out.cursors = cursors.length;
  out.cursor_shown = w.getComputedStyle(cursors[1]).display !== 'none';
  out.cursor_at = [cursors[0].style.left, cursors[0].style.top];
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
  EXPECT_EQ(result["checked"], true);
  EXPECT_NE(result["label"].get<std::string>().find("show the reference in its place"), std::string::npos);
  // The reference once, yours (with the control), the heat map: no picture twice.
  ASSERT_EQ(result["figures"].size(), 3u) << result.dump(2);
  EXPECT_EQ(result["figures"][0], "Reference");
  EXPECT_EQ(result["again"], "hidden");
  EXPECT_EQ(result["unpacked"], true) << result.dump(2);
  const std::string readout = result["readout"];
  EXPECT_EQ(readout.rfind("Pixel (63, 83) from the top left: reference (0.800, 0.800, 0.722), yours (0.000, "
                          "0.000, 0.000), tolerance 0.",
                          0),
            0u)
      << readout;
  // The keyboard.
  EXPECT_EQ(result["tab_stops"], nlohmann::json::array({0, 0, 0}));
  for (const auto& label : result["labels"]) EXPECT_NE(label.get<std::string>().find("Arrow keys"), std::string::npos);
  EXPECT_EQ(result["live"], "polite");
  EXPECT_EQ(result["described"], true);
  EXPECT_EQ(result["focused"], true);
  EXPECT_EQ(result["on_focus"], nlohmann::json::array({63, 83})) << result["on_focus_text"];
  EXPECT_EQ(result["on_focus_text"], readout) << "the same pixel, by keyboard, reads the same";
  EXPECT_EQ(result["scrolls"], false) << "an arrow key over a picture must not scroll the page";
  EXPECT_EQ(result["right"], nlohmann::json::array({64, 83}));
  EXPECT_EQ(result["shift_down"], nlohmann::json::array({64, 91}));
  EXPECT_EQ(result["left_edge"], nlohmann::json::array({0, 91}));
  EXPECT_EQ(result["home"], nlohmann::json::array({63, 83}));
  EXPECT_EQ(result["other_key"], true) << "keys the readout does not use keep their default";
  EXPECT_EQ(result["cursors"], 3);
  EXPECT_EQ(result["cursor_shown"], true);
  EXPECT_EQ(result["cursor_at"], nlohmann::json::array({"49.2188%", "64.8438%"}));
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
  // What a student who did not compile got wrong, with its file and line, in its own colour.
  const dan = [...d.querySelectorAll('#students tbody tr')].find(r => r.cells[0].textContent === 'dan');
  out.dan_findings = dan.cells[4].textContent;
  out.dan_status = dan.cells[1].className;
  out.dan_colour = w.getComputedStyle(dan.cells[1]).color;
  out.fail_colour = w.getComputedStyle(d.querySelector('#students td.status-wrong')).color;
  out.axe = await axe();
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
  EXPECT_TRUE(std::regex_search(result["dan_findings"].get<std::string>(), std::regex(R"(^phong_vert\.glsl:19:5: .*gl_position)")))
      << result["dan_findings"];
  EXPECT_EQ(result["dan_status"], "status-error");
  EXPECT_NE(result["dan_colour"], result["fail_colour"]);
  EXPECT_EQ(result["axe"], nlohmann::json::array()) << result["axe"].dump(2);

  // A student's report from `grade` holds the pictures of where the mistake shows most.
  const BrowserRun erin =
      open_in_browser(out / "erin" / "report.html", std::string(kImages) + "out.axe = await axe();", dir_ / "scratch");
  EXPECT_TRUE(erin.console.empty()) << erin.console.front();
  EXPECT_GE(erin.result["images"].get<int>(), 8) << erin.output;
  EXPECT_EQ(erin.result["broken"], nlohmann::json::array()) << erin.result.dump(2);
  EXPECT_EQ(erin.result["axe"], nlohmann::json::array()) << erin.result["axe"].dump(2);
}

// What the light and the dark scheme must each hold beyond what axe-core checks: the page
// paints its own background, in the scheme asked for, and every swatch of the heat map's key
// and every bar's track has an edge of at least 3:1 against it (WCAG 1.4.11).
constexpr const char* kScheme = R"js(
  const rgb = (c) => (c.match(/[\d.]+/g) || []).slice(0, 3).map(Number);
  const luminance = ([r, g, b]) => {
    const f = (v) => (v /= 255) <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4;
    return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
  };
  const ratio = (a, b) => {
    const [x, y] = [luminance(rgb(a)), luminance(rgb(b))].sort((p, q) => q - p);
    return (x + 0.05) / (y + 0.05);
  };
  out.dark = w.matchMedia('(prefers-color-scheme: dark)').matches;
  const page = w.getComputedStyle(d.body).backgroundColor;
  out.page = page;
  out.page_luminance = luminance(rgb(page));
  out.edges = [...d.querySelectorAll('.swatch, .track')].map(e => ratio(w.getComputedStyle(e).borderTopColor, page))
      .filter(r => r < 3).map(r => r.toFixed(2));
  out.edge_count = d.querySelectorAll('.swatch, .track').length;
  out.axe = await axe();
)js";

TEST_F(BrowserTest, EveryKindOfPagePassesAxeCoreInTheLightAndTheDarkScheme) {
  const fs::path samples = fs::path(GRADER_SOURCE_DIR) / "submissions/phong";
  std::vector<std::pair<std::string, fs::path>> pages;
  for (const auto& [sample, verdict] : std::vector<std::pair<std::string, int>>{
           {"mistake-reflect-wrong-sign", 1}, {"correct-clamp", 0}, {"compile-error-typo", 1},
           {"link-error-varying-type-mismatch", 1}}) {
    const fs::path out = dir_ / sample;
    CommandResult r = run_grader("check phong '" + (samples / sample).string() + "' --out '" + out.string() + "' --quiet");
    ASSERT_EQ(r.exit_code, verdict) << r.output;
    pages.emplace_back(sample, out / "report.html");
  }
  const fs::path root = dir_ / "class";
  fs::create_directories(root);
  for (const char* student : {"correct-clamp", "compile-error-typo", "mistake-half-lambert"})
    fs::copy(samples / student, root / student, fs::copy_options::recursive);
  CommandResult r = run_grader("grade phong '" + root.string() + "' --out '" + (dir_ / "graded").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  pages.emplace_back("class index", dir_ / "graded" / "index.html");
  pages.emplace_back("a student's report from grade", dir_ / "graded" / "mistake-half-lambert" / "report.html");
  for (const bool dark : {false, true}) {
    for (const auto& [name, page] : pages) {
      SCOPED_TRACE(name + (dark ? ", dark scheme" : ", light scheme"));
      const BrowserRun run =
          open_in_browser(page, std::string(kImages) + kAccessibility + kScheme, dir_ / "scratch", {.dark = dark});
      const nlohmann::json& result = run.result;
      ASSERT_TRUE(result.is_object() && !result.empty()) << run.output;
      EXPECT_FALSE(result.contains("harness_error")) << result.dump(2);
      EXPECT_TRUE(run.console.empty()) << run.console.front();
      EXPECT_EQ(result["dark"], dark) << "Chromium did not take the scheme";
      EXPECT_NE(result["page"], "rgba(0, 0, 0, 0)") << "the page paints no background of its own";
      if (dark) EXPECT_LT(result["page_luminance"].get<double>(), 0.05) << result["page"];
      else EXPECT_GT(result["page_luminance"].get<double>(), 0.9) << result["page"];
      EXPECT_EQ(result["edges"], nlohmann::json::array()) << "edges under 3:1";
      EXPECT_EQ(result["accessibility"], nlohmann::json::array()) << result["accessibility"].dump(2);
      EXPECT_EQ(result["broken"], nlohmann::json::array()) << result.dump(2);
      EXPECT_EQ(result["axe"], nlohmann::json::array()) << result["axe"].dump(2);
    }
  }
}

TEST_F(BrowserTest, WithoutJavaScriptTheSwapStillWorksAndWhatNeedsJavaScriptSaysSo) {
  const fs::path samples = fs::path(GRADER_SOURCE_DIR) / "submissions/phong";
  const fs::path report = dir_ / "report";
  CommandResult r = run_grader("check phong '" + (samples / "mistake-reflect-wrong-sign").string() + "' --out '" +
                               report.string() + "' --quiet");
  ASSERT_EQ(r.exit_code, 1) << r.output;
  const BrowserRun page = open_in_browser(report / "report.html", R"js(
  out.scripts_ran = [...d.querySelectorAll('.cursor')].length > 0 || !!w.graderPixels;
  const swap = d.querySelector('input.swap');
  const reference = swap.closest('figure').querySelector('img.ref');
  out.before = w.getComputedStyle(reference).visibility;
  swap.click();
  out.after = w.getComputedStyle(reference).visibility;
  out.readouts = [...d.querySelectorAll('.readout')].map(e => e.textContent);
  out.focusable_pictures = [...d.querySelectorAll('.stack[tabindex]')].length;
)js",
                                          dir_ / "scratch", {.scripts = false});
  ASSERT_TRUE(page.result.is_object() && !page.result.empty()) << page.output;
  EXPECT_FALSE(page.result.contains("harness_error")) << page.result.dump(2);
  EXPECT_EQ(page.result["scripts_ran"], false) << "the frame was to have scripts off";
  EXPECT_EQ(page.result["before"], "hidden");
  EXPECT_EQ(page.result["after"], "visible") << "the swap is to work without JavaScript";
  ASSERT_FALSE(page.result["readouts"].empty());
  for (const auto& text : page.result["readouts"])
    EXPECT_NE(text.get<std::string>().find("needs JavaScript"), std::string::npos) << text;
  EXPECT_EQ(page.result["focusable_pictures"], 0) << "no stop of the Tab key that does nothing";

  const fs::path root = dir_ / "class";
  fs::create_directories(root);
  for (const char* student : {"correct-clamp", "mistake-half-lambert"})
    fs::copy(samples / student, root / student, fs::copy_options::recursive);
  r = run_grader("grade phong '" + root.string() + "' --out '" + (dir_ / "graded").string() + "' --no-html");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const BrowserRun index = open_in_browser(dir_ / "graded" / "index.html", R"js(
  out.buttons = d.querySelectorAll('button').length;
  const note = d.querySelector('.needs-script');
  out.note = note ? note.textContent : '';
  out.note_shown = !!note && note.getClientRects().length > 0;
  out.links = d.querySelectorAll('#students a').length;
)js",
                                           dir_ / "scratch", {.scripts = false});
  ASSERT_TRUE(index.result.is_object() && !index.result.empty()) << index.output;
  EXPECT_FALSE(index.result.contains("harness_error")) << index.result.dump(2);
  EXPECT_EQ(index.result["buttons"], 0) << "a sort button that does nothing without JavaScript";
  EXPECT_EQ(index.result["note_shown"], true) << index.result.dump(2);
  EXPECT_NE(index.result["note"].get<std::string>().find("needs JavaScript"), std::string::npos);
  EXPECT_EQ(index.result["links"], 2);
}

}  // namespace
}  // namespace grader::testing
