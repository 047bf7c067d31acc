// The HTML pages (html.h): one submission's report and the class index, with their style sheet
// and scripts inline (a page opened from a folder loads nothing else). Long because the pages
// carry their own CSS and JavaScript; one writer.
#include "report/html.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "report/images.h"
#include "report/json.h"
#include "report/score.h"
#include "report/markup.h"

namespace grader::report {
namespace {

std::string esc(const std::string& text) { return escape_markup(text); }

// One style sheet for both pages: readable without it, no web fonts, a light and a dark scheme
// that each paint their own background (every text colour holds 4.5:1 against the page, the
// code box and a marked line; the key's swatches and the bars' tracks have an edge of 3:1;
// tests/e2e/browser checks both schemes with axe-core). The banners keep white on a deep
// colour in both schemes.
constexpr const char* kStyle = R"css(
:root { color-scheme: light dark; --page: #ffffff; --text: #1f2328; --ok: #1a7f37; --wrong: #c62828;
  --untested: #9a6700; --muted: #57606a; --link: #0969da; --line: #d0d7de; --edge: #57606a;
  --mark: #fff3b0; --code: #f6f8fa; --track: #e5e7eb; --banner-fail: #b42318; --banner-pass: #1a7f37;
  --banner-class: #374151; --focus: #0969da; }
@media (prefers-color-scheme: dark) { :root { --page: #0d1117; --text: #e6edf3; --ok: #3fb950;
  --wrong: #ff7b72; --untested: #d29922; --muted: #9198a1; --link: #4493f8; --line: #3d444d;
  --edge: #9198a1; --mark: #4d3d00; --code: #161b22; --track: #30363d; --focus: #4493f8; } }
* { box-sizing: border-box; }
html { background: var(--page); color: var(--text); }
body { font: 15px/1.5 system-ui, sans-serif; margin: 0 auto; max-width: 72rem; padding: 0 1rem 3rem;
  background: var(--page); color: var(--text); }
a { color: var(--link); }
:focus-visible { outline: 3px solid var(--focus); outline-offset: 2px; }
header.banner { border-radius: 0 0 10px 10px; padding: 1rem 1.25rem; color: #fff; background: var(--banner-fail); }
header.banner.pass { background: var(--banner-pass); }
header.banner.class { background: var(--banner-class); }
header.banner a { color: #fff; }
td.score { white-space: nowrap; }
header.banner .verdict { font-size: 1.6rem; font-weight: 650; margin: 0; }
header.banner .score { font-size: 1.2rem; }
h2 { margin-top: 2rem; border-bottom: 1px solid var(--line); }
code, pre, .listing { font-family: ui-monospace, monospace; font-size: 13px; }
.status-ok { color: var(--ok); } .status-wrong { color: var(--wrong); } .status-untested { color: var(--untested); }
.status-error { color: var(--untested); }
ul.terms { list-style: none; padding: 0; display: flex; flex-wrap: wrap; gap: .5rem 1.5rem; }
ul.terms li { font-weight: 600; }
article.finding { border: 1px solid var(--line); border-left: 6px solid var(--wrong); border-radius: 6px;
  padding: .25rem 1rem 1rem; margin: 1rem 0; }
article.finding.warning { border-left-color: var(--untested); }
article.finding h3 { margin-bottom: .25rem; }
.hint { font-weight: 600; } .hint::before { content: "Try: "; }
.mistake, .where { color: var(--muted); }
.row { display: flex; flex-wrap: wrap; gap: 1rem; margin: .75rem 0; }
.row h4 { flex-basis: 100%; margin: .5rem 0 0; }
figure { margin: 0; text-align: center; }
figcaption { font-size: 13px; color: var(--muted); max-width: 256px; }
figcaption label { color: var(--text); cursor: pointer; }
.stack { position: relative; width: 256px; height: 256px; }
.stack img { position: absolute; inset: 0; width: 256px; height: 256px; image-rendering: pixelated;
  border: 1px solid var(--line); }
.flip .ref { visibility: hidden; }
.flip:has(input.swap:checked) .ref, .flip .stack:hover .ref { visibility: visible; }
.flip:has(input.swap:checked) .stack:hover .ref { visibility: hidden; }
.readout { font-size: .9rem; color: var(--muted); min-height: 1.3em; flex-basis: 100%; margin: 0; }
.marker { position: absolute; width: 18px; height: 18px; margin: -9px 0 0 -9px; border: 2px solid #ff0;
  border-radius: 50%; box-shadow: 0 0 0 1px #000; pointer-events: none; }
.cursor { position: absolute; border: 2px solid #fff; outline: 2px solid #000; pointer-events: none; display: none; }
.stack:focus-visible .cursor, .stack.reading .cursor { display: block; }
button { font: inherit; padding: .2rem .6rem; cursor: pointer; }
.legend span.swatch { display: inline-block; width: 1em; height: 1em; vertical-align: -.15em;
  border: 1px solid var(--edge); margin-right: .3em; }
.listing { border: 1px solid var(--line); border-radius: 6px; background: var(--code); overflow-x: auto;
  margin: .5rem 0 1rem; }
.listing table { border-collapse: collapse; width: 100%; }
.listing td { padding: 0 .6rem; white-space: pre; vertical-align: top; }
.listing td.ln { text-align: right; color: var(--muted); user-select: none; width: 1%; }
.listing tr.marked { background: var(--mark); }
.listing tr.marked td.ln { color: var(--text); font-weight: 600; }
.listing tr.message td { white-space: pre-wrap; color: var(--wrong); font-weight: 600; }
.listing tr.message.warning td { color: var(--untested); }
.listing tr.gap td { color: var(--muted); }
table.data { border-collapse: collapse; width: 100%; }
table.data th, table.data td { text-align: left; padding: .3rem .6rem; border-bottom: 1px solid var(--line); }
table.data th button { border: 0; background: none; color: inherit; font-weight: 700; padding: 0; }
table.data th[aria-sort="ascending"] button::after { content: " \25B2"; }
table.data th[aria-sort="descending"] button::after { content: " \25BC"; }
.track { display: inline-block; width: 8rem; height: .9em; background: var(--track); vertical-align: -.1em;
  border-radius: 2px; overflow: hidden; border: 1px solid var(--edge); }
.bar { display: block; height: 100%; min-width: 2px; background: var(--wrong); }
.needs-script { color: var(--muted); font-size: .9rem; }
footer { margin-top: 3rem; color: var(--muted); font-size: 13px; }
)css";

// The report's script: the pixel readout, by pointer and by keyboard. Without JavaScript the
// page loses only this (the swap is a checkbox that CSS follows, and the readout's paragraph
// says what it would do).
constexpr const char* kReportScript = R"js(
// The pass's pixels, from its pixels script (report/images.h, pixel_data_path): nine planes,
// each row as differences from the left, zlib-compressed.
async function unpack(data) {
  const packed = Uint8Array.from(atob(data.z), (c) => c.charCodeAt(0));
  const stream = new Blob([packed]).stream().pipeThrough(new DecompressionStream("deflate"));
  const p = new Uint8Array(await new Response(stream).arrayBuffer());
  if (p.length !== data.w * data.h * 9) throw new Error("the pixels script is cut short");
  for (let row = 0; row < 9 * data.h; ++row)
    for (let x = 1, i = row * data.w + 1; x < data.w; ++x, ++i) p[i] += p[i - 1];
  return p;
}
for (const row of document.querySelectorAll(".row[data-pixels]")) {
  const data = (window.graderPixels || {})[row.dataset.pixels];
  const out = row.querySelector(".readout");
  if (!data || !out) continue;
  if (typeof DecompressionStream === "undefined") {
    out.textContent = "This browser cannot unpack the pixel readout (it needs DecompressionStream: " +
        "Chrome 80, Firefox 113, Safari 16.4 or newer); the pictures and numbers above are all there.";
    continue;
  }
  const n = data.w * data.h;
  const stacks = [...row.querySelectorAll(".stack")];
  const ringed = [Number(row.dataset.x ?? data.w >> 1), Number(row.dataset.y ?? data.h >> 1)];
  let pixels = null, at = ringed.slice();
  out.textContent = "Unpacking the pictures' pixels for the readout...";
  unpack(data).then((p) => {
    pixels = p;
    out.textContent = "Point at a picture to read its pixel: the reference, yours and the tolerance there. " +
        "Or press Tab to reach a picture and move over it with the arrow keys (Shift: 8 pixels, Home: the ringed pixel).";
    for (const stack of stacks) {
      const cursor = document.createElement("span");
      cursor.className = "cursor";
      cursor.style.width = cursor.style.height = (100 / data.w) + "%";
      stack.appendChild(cursor);
      stack.tabIndex = 0;
      stack.setAttribute("role", "group");
      stack.setAttribute("aria-label", (stack.querySelector("img") || {}).alt +
          ". Arrow keys move a cursor over the picture; its pixel is read out below it.");
      if (out.id) stack.setAttribute("aria-describedby", out.id);
    }
  }, (e) => { out.textContent = "The pixel readout could not be unpacked (" + e.message + ")."; });
  const colour = (first, i) => pixels[(first + 3) * n + i] === 0 ? "nothing (no object)" :
      pixels[(first + 3) * n + i] === 1 ? "NaN or infinity" :
      "(" + [0, 1, 2].map((k) => (pixels[(first + k) * n + i] / 255).toFixed(3)).join(", ") + ")";
  const read = (x, y) => {
    at = [x, y];
    const i = y * data.w + x, tol = pixels[8 * n + i];
    out.textContent = "Pixel (" + x + ", " + y + ") from the top left: reference " + colour(0, i) +
        ", yours " + colour(4, i) + ", tolerance " + (tol >= 255 ? "0.25 or more" : (tol / 1020).toFixed(3)) +
        " (as the pictures show them, in steps of 1/255).";
    for (const cursor of row.querySelectorAll(".cursor")) {
      cursor.style.left = (100 * x / data.w) + "%";
      cursor.style.top = (100 * y / data.h) + "%";
    }
  };
  for (const stack of stacks) {
    stack.addEventListener("mousemove", (e) => {
      if (!pixels) return;
      const r = stack.getBoundingClientRect();
      read(Math.max(0, Math.min(data.w - 1, Math.floor((e.clientX - r.left) / r.width * data.w))),
           Math.max(0, Math.min(data.h - 1, Math.floor((e.clientY - r.top) / r.height * data.h))));
    });
    stack.addEventListener("focus", () => { if (pixels) { stack.classList.add("reading"); read(at[0], at[1]); } });
    stack.addEventListener("blur", () => stack.classList.remove("reading"));
    stack.addEventListener("keydown", (e) => {
      if (!pixels) return;
      const step = e.shiftKey ? 8 : 1;
      const moves = {ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step]};
      let [x, y] = at;
      if (e.key === "Home") [x, y] = ringed;
      else if (moves[e.key]) { x += moves[e.key][0]; y += moves[e.key][1]; }
      else return;
      e.preventDefault();
      read(Math.max(0, Math.min(data.w - 1, x)), Math.max(0, Math.min(data.h - 1, y)));
    });
  }
}
)js";

// The class index's script: the column headers become sort buttons (without JavaScript they
// stay plain headers, and a line under the table says sorting needs it).
constexpr const char* kSortScript = R"js(
const table = document.getElementById("students");
for (const header of table.querySelectorAll("th[data-key]")) {
  const button = document.createElement("button");
  button.type = "button";
  button.textContent = header.textContent;
  header.textContent = "";
  header.appendChild(button);
  button.addEventListener("click", () => {
    const column = [...header.parentNode.children].indexOf(header);
    const ascending = header.getAttribute("aria-sort") !== "ascending";
    for (const other of table.querySelectorAll("th[data-key]")) other.removeAttribute("aria-sort");
    header.setAttribute("aria-sort", ascending ? "ascending" : "descending");
    const numeric = header.dataset.type === "number";
    const body = table.tBodies[0];
    const rows = [...body.rows];
    rows.sort((a, b) => {
      const x = a.cells[column].dataset.value, y = b.cells[column].dataset.value;
      const order = numeric ? Number(x) - Number(y) : x.localeCompare(y);
      return ascending ? order : -order;
    });
    for (const row of rows) body.appendChild(row);
  });
}
)js";

std::string page(const std::string& title, const std::string& body, const char* script) {
  std::ostringstream out;
  out << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>" << esc(title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n"
      << body << "<script>" << script << "</script>\n</body>\n</html>\n";
  return out.str();
}

std::string number(double value, const char* format = "%.1f") {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string rgb_text(const std::array<float, 3>& c) {
  std::string out(1, '(');  // not "(" + std::string: GCC 12 at -O3 warns falsely (-Wrestrict)
  out += number(c[0], "%.3f");
  out += ", ";
  out += number(c[1], "%.3f");
  out += ", ";
  out += number(c[2], "%.3f");
  out += ')';
  return out;
}

std::string headline(const Report& report, std::size_t wrong_terms) {
  switch (report.verdict) {
    case Verdict::pass:
      return "Passed: every term matches the reference";
    case Verdict::fail:
      if (wrong_terms == 0) return "Not yet: the picture differs from the reference";
      return "Not yet: " + std::to_string(wrong_terms) +
             (wrong_terms == 1 ? " term differs" : " terms differ") + " from the reference";
    case Verdict::missing_file:
      return "A shader file is missing from your submission";
    case Verdict::compile_error:
      return "Your shaders do not compile yet";
    case Verdict::link_error:
      return "Your shaders compile but do not link";
    case Verdict::interface_error:
      return "Your shaders lack what the task needs to drive them";
    case Verdict::timeout:
      return "Grading your shaders took too long";
    case Verdict::crash:
      return "The shader compiler or driver crashed on your shaders";
  }
  return verdict_name(report.verdict);
}

// The yellow ring on the pixel a finding talks about.
std::string marker(const Finding& f, int resolution) {
  if (!f.pixel || resolution <= 0) return "";
  const double x = 100.0 * ((*f.pixel)[0] + 0.5) / resolution, y = 100.0 * ((*f.pixel)[1] + 0.5) / resolution;
  return "<span class=\"marker\" style=\"left:" + number(x, "%.2f") + "%;top:" + number(y, "%.2f") +
         "%\"></span>";
}

// How the page names the files beside it (report/images.h): by their paths, or, for a page
// that must stand alone (submission_html with files), each file `held` has inline: a picture as
// a data URI, a pixels script as the script itself. A file it lacks stays named by its path.
struct PageFiles {
  const MemoryFiles* held = nullptr;

  // What a src or href names: the path, or the picture as "data:image/png;base64,...".
  std::string url(const std::string& path) const {
    const std::string* bytes = held ? held->find(path) : nullptr;
    return bytes ? png_data_uri(*bytes) : path;
  }
  // The script element that runs a pixels script.
  std::string script(const std::string& path) const {
    const std::string* text = held ? held->find(path) : nullptr;
    return text ? "<script>" + inline_script(*text) + "</script>"
                : "<script src=\"" + esc(path) + "\"></script>";
  }
  // A script's text inside <script>...</script>, where "</" would end the element (at
  // "</script") and "<!--" would change how the rest is read: their "/" and "!" escaped, which
  // a JavaScript string reads as the same characters (a pixels script could hold them only in
  // a string: its key is a file name, its pixels base64).
  static std::string inline_script(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
      out += text[i];
      if (text[i] == '<' && (text.compare(i + 1, 1, "/") == 0 || text.compare(i + 1, 3, "!--") == 0))
        out += '\\';
    }
    return out;
  }
};

std::string image(const std::string& path, const std::string& alt, const char* cls = nullptr) {
  return std::string("<img") + (cls ? std::string(" class=\"") + cls + "\"" : "") + " src=\"" + esc(path) +
         "\" alt=\"" + esc(alt) + "\" width=\"256\" height=\"256\">";
}

// Where a ring is (marker), as the readout's starting pixel: data-x and data-y of its row.
std::string ring_pixel(const Finding* f) {
  if (f == nullptr || !f->pixel) return "";
  return " data-x=\"" + std::to_string((*f->pixel)[0]) + "\" data-y=\"" + std::to_string((*f->pixel)[1]) + "\"";
}

// One pass of one setup: the swap control, reference, submission and heat map side by side.
// `names_setup`: the title says which scene and light already (else the pictures' alt text adds
// it). `heading`: its title's level, one below the section it is in ("h3", "h4"). `readout`: the
// row reads its pixels out under the pointer and the keyboard's cursor (its pixels script was
// written beside it), numbered so that its paragraph has an id of its own; 0: no readout.
// `ringed`: the finding whose pixel is ringed, where the keyboard's cursor starts.
std::string pass_row(const PageFiles& files, const spec::SetupName& setup, const std::string& pass,
                     const std::string& title, bool names_setup, const std::string& ring, const char* heading,
                     int readout = 0, const Finding* ringed = nullptr) {
  const std::string reference = files.url(image_path(setup, pass, "reference"));
  const std::string submission = files.url(image_path(setup, pass, "submission"));
  const std::string difference = files.url(image_path(setup, pass, "difference"));
  // What each picture is, for those who cannot see it: which of the three, the pass, the setup.
  const std::string what =
      names_setup ? title : title + ", scene " + setup.scene + " under light " + setup.light;
  std::ostringstream out;
  // The reference, then yours with the control that shows the reference in its place (no second
  // copy of the reference), then the heat map. The control is a checkbox that the style sheet
  // follows, so it works without JavaScript.
  out << "<div class=\"row\" data-pass=\"" << esc(pass) << "\"";
  if (readout > 0) out << " data-pixels=\"" << esc(pixel_data_key(setup, pass)) << "\"" << ring_pixel(ringed);
  out << ">\n<" << heading << ">" << esc(title) << "</" << heading << ">\n"
      << "<figure><div class=\"stack\">" << image(reference, "The reference: " + what) << ring
      << "</div><figcaption>Reference</figcaption></figure>\n"
      << "<figure class=\"flip\"><div class=\"stack\">" << image(submission, "Yours: " + what, "sub")
      << image(reference, "The reference, in place of yours: " + what, "ref") << ring << "</div>\n"
      << "<figcaption>Yours; <label><input type=\"checkbox\" class=\"swap\"> show the reference in its "
         "place</label>, or hold the pointer over the picture</figcaption></figure>\n"
      << "<figure><div class=\"stack\">"
      << image(difference, "Where yours differs from the reference (the heat map): " + what) << ring
      << "</div><figcaption>Difference (key below; <a href=\""
      << esc(files.url(image_path(setup, pass, "tolerance"))) << "\">tolerance</a>)</figcaption></figure>\n";
  if (readout > 0)
    out << "<p class=\"readout\" id=\"readout-" << readout
        << "\" aria-live=\"polite\">The pixel readout needs JavaScript: with it on, point at a picture, or "
           "reach it with the Tab key and the arrow keys, to read the reference, yours and the tolerance "
           "at a pixel.</p>\n"
        << files.script(pixel_data_path(setup, pass)) << "\n";
  out << "</div>\n";
  return out.str();
}

bool imaged(const Report& report, const spec::SetupName& setup) {
  return std::find(report.imaged_setups.begin(), report.imaged_setups.end(), setup) !=
         report.imaged_setups.end();
}

// The report's entry for a setup, or nullptr.
const SceneReport* scene_of(const Report& report, const spec::SetupName& setup) {
  for (const SceneReport& scene : report.scenes)
    if (scene.name == setup) return &scene;
  return nullptr;
}

// "scene sphere under light back (a rotated sphere; light: from behind ...)": the task file's
// words for it when it has them.
std::string scene_words(const Report& report, const spec::SetupName& setup) {
  std::string words = "scene " + setup.scene + " under light " + setup.light;
  const SceneReport* scene = scene_of(report, setup);
  if (scene && !scene->description.empty()) words += " (" + scene->description + ")";
  return words;
}

// The size of a setup's pictures: its scene's own, or the report's.
int setup_resolution(const Report& report, const spec::SetupName& setup) {
  const SceneReport* scene = scene_of(report, setup);
  return scene && scene->resolution > 0 ? scene->resolution : report.resolution;
}

bool is_lighting_term(const std::string& term) {
  const std::optional<spec::Term> parsed = spec::parse_term(term);
  return parsed && *parsed != spec::Term::geometry;
}

// Findings with the same code and words (a mistake that makes several terms wrong) as one.
std::string findings_section(const Report& report, const PageFiles& files) {
  std::ostringstream out;
  const std::vector<std::pair<spec::SetupName, std::string>> readouts = readout_passes(report.findings);
  std::vector<bool> shown(report.findings.size(), false);
  std::size_t count = 0;
  int readout_rows = 0;
  for (std::size_t i = 0; i < report.findings.size(); ++i) {
    const Finding& f = report.findings[i];
    if (shown[i] || f.severity == Severity::info) continue;
    std::vector<const Finding*> group;
    for (std::size_t j = i; j < report.findings.size(); ++j) {
      const Finding& same = report.findings[j];
      if (j != i && (same.code != f.code || same.message != f.message)) continue;
      shown[j] = true;
      group.push_back(&same);
    }
    std::vector<std::string> terms;
    for (const Finding* g : group)
      if (g->term) terms.push_back(spec::term_name(*g->term));
    const bool error = f.severity == Severity::error;
    std::string heading = error ? "Something is wrong" : "Worth a look";
    if (!terms.empty()) {
      heading.clear();
      for (std::size_t t = 0; t < terms.size(); ++t)
        heading += (t == 0 ? "" : t + 1 == terms.size() ? " and " : ", ") + terms[t];
      if (error) heading += terms.size() > 1 ? " are wrong" : " is wrong";
    }
    heading[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(heading[0])));
    out << "<article class=\"finding" << (error ? "" : " warning") << "\" id=\"finding-" << ++count
        << "\" data-code=\"" << esc(code_name(f.code)) << "\">\n<h3>" << esc(heading) << " <code>"
        << esc(code_name(f.code)) << "</code></h3>\n<p class=\"message\">" << esc(f.message) << "</p>\n";
    if (!f.hint.empty()) out << "<p class=\"hint\">" << esc(f.hint) << "</p>\n";
    if (const MistakeCode* mistake = explaining_mistake(f))
      out << "<p class=\"mistake\">A known mistake (<code>" << esc(mistake->code)
          << "</code>) renders like yours, within the tolerance, "
          << (f.agreement >= 0.9995
                  ? std::string("on every pixel of every scene")
                  : "on at least " + number(100.0 * f.agreement) + "% of the pixels of every scene")
          << ".</p>\n";
    std::vector<spec::SetupName> full_rows;
    for (const Finding* g : group) {
      if (g->scene.empty()) continue;
      const std::string term = g->term ? spec::term_name(*g->term) : "";
      out << "<p class=\"where\">" << esc(term.empty() ? std::string("It") : term) << " shows most in "
          << esc(scene_words(report, g->scene));
      if (g->pixel && g->expected && g->actual)
        out << "; at the ringed pixel (" << (*g->pixel)[0] << ", " << (*g->pixel)[1]
            << ", counted from the top left) the reference is " << rgb_text(*g->expected) << " and yours "
            << rgb_text(*g->actual);
      out << ".</p>\n";
      if (!imaged(report, g->scene)) continue;
      const std::string ring = marker(*g, setup_resolution(report, g->scene));
      // The passes whose pixels the session wrote (report::readout_passes) offer the readout.
      auto readout = [&](const std::string& pass) {
        return std::find(readouts.begin(), readouts.end(), std::pair{g->scene, pass}) != readouts.end()
                   ? ++readout_rows
                   : 0;
      };
      if (std::find(full_rows.begin(), full_rows.end(), g->scene) == full_rows.end()) {
        full_rows.push_back(g->scene);
        out << pass_row(files, g->scene, "full", "The whole picture, " + scene_words(report, g->scene), true,
                        ring, "h4", readout("full"), g);
      }
      if (is_lighting_term(term))
        out << pass_row(files, g->scene, term, "The " + term + " term alone", false, ring, "h4",
                        readout(term), g);
    }
    out << "</article>\n";
  }
  if (count == 0) return "";
  return "<section id=\"findings\">\n<h2>What to look at</h2>\n" + out.str() + "</section>\n";
}

// Columns count code points, as editors do; a tab moves to the next multiple of four.
std::string expand_tabs(const std::string& line, int column, int* visual_column) {
  std::string out;
  int visual = 0, character = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto byte = static_cast<unsigned char>(line[i]);
    const bool starts_character = (byte & 0xC0) != 0x80;
    if (starts_character) {
      ++character;
      if (character == column && visual_column) *visual_column = visual;
    }
    if (line[i] == '\t') {
      const int to = (visual / 4 + 1) * 4;
      out.append(static_cast<std::size_t>(to - visual), ' ');
      visual = to;
      continue;
    }
    if (line[i] == '\r') continue;
    out += line[i];
    if (starts_character) ++visual;
  }
  if (visual_column && column > character) *visual_column = visual;
  return out;
}

std::string diagnostics_section(const Report& report) {
  if (report.diagnostics.empty()) return "";
  std::ostringstream out;
  out << "<section id=\"diagnostics\">\n<h2>Compiler messages</h2>\n";
  std::set<std::string> listed;
  for (const SourceFile& source : report.sources) {
    std::vector<const Diagnostic*> here;
    for (const Diagnostic& d : report.diagnostics)
      if (d.where.file == source.name && d.where.line > 0) here.push_back(&d);
    if (here.empty()) continue;
    listed.insert(source.name);
    std::vector<std::string> lines;
    std::stringstream text(source.text);
    for (std::string line; std::getline(text, line);) lines.push_back(line);
    std::set<int> show;
    for (const Diagnostic* d : here)
      for (int l = d->where.line - 2; l <= d->where.line + 2; ++l)
        if (l >= 1 && l <= static_cast<int>(lines.size())) show.insert(l);
    out << "<h3><code>" << esc(source.name) << "</code></h3>\n<div class=\"listing\" data-file=\""
        << esc(source.name) << "\"><table>\n";
    int previous = 0;
    for (int l : show) {
      if (previous != 0 && l != previous + 1)
        out << "<tr class=\"gap\"><td class=\"ln\">&#8942;</td><td></td></tr>\n";
      previous = l;
      bool marked = false;
      for (const Diagnostic* d : here) marked |= d->where.line == l;
      out << "<tr" << (marked ? " class=\"marked\"" : "") << " data-line=\"" << l << "\"><td class=\"ln\">"
          << l << "</td><td>" << esc(expand_tabs(lines[static_cast<std::size_t>(l - 1)], 0, nullptr))
          << "</td></tr>\n";
      for (const Diagnostic* d : here) {
        if (d->where.line != l) continue;
        int caret = 0;
        if (d->where.column > 0) expand_tabs(lines[static_cast<std::size_t>(l - 1)], d->where.column, &caret);
        out << "<tr class=\"message" << (d->severity == Severity::error ? "" : " warning")
            << "\"><td></td><td>"
            << (d->where.column > 0 ? std::string(static_cast<std::size_t>(caret), ' ') + "^ "
                                    : std::string())
            << esc(std::string(severity_name(d->severity)) + ": " + d->message) << "</td></tr>\n";
      }
    }
    out << "</table></div>\n";
  }
  // Messages that have no line to show them at (a missing file, the linker).
  std::ostringstream rest;
  for (const Diagnostic& d : report.diagnostics) {
    if (listed.count(d.where.file) && d.where.line > 0) continue;
    std::string place = d.where.file.empty() ? std::string("link") : d.where.file;
    if (d.where.line > 0) place += ':' + std::to_string(d.where.line);
    rest << "<li><code>" << esc(place)
         << "</code>: " << esc(std::string(severity_name(d.severity)) + ": " + d.message) << "</li>\n";
  }
  if (!rest.str().empty()) out << "<ul class=\"messages\">\n" << rest.str() << "</ul>\n";
  out << "</section>\n";
  return out.str();
}

std::string gallery_section(const Report& report, const PageFiles& files) {
  if (report.imaged_setups.empty()) return "";
  std::ostringstream out;
  out << "<section id=\"scenes\">\n<h2>Every scene</h2>\n";
  for (const spec::SetupName& setup : report.imaged_setups) {
    std::string wrong;
    if (const SceneReport* scene = scene_of(report, setup))
      for (spec::Term term : scene->wrong) {
        if (!wrong.empty()) wrong += ", ";
        wrong += spec::term_name(term);
      }
    out << pass_row(
        files, setup, "full",
        scene_words(report, setup) +
            (wrong.empty() ? std::string(": every term within tolerance here") : ": wrong here: " + wrong),
        true, "", "h3");
  }
  out << "</section>\n";
  return out.str();
}

// The key to the heat maps, in the colours report/images.h paints them.
std::string legend() {
  auto swatch = [](const Rgb& c) {
    return "<span class=\"swatch\" style=\"background:" + css_colour(c) + "\"></span>";
  };
  return "<section class=\"legend\" id=\"legend\">\n<h2>Reading the difference pictures</h2>\n<p>" +
         swatch(kHeatMatchLight) + "grey: matches the reference (the object, dimmed)\n&nbsp; " +
         swatch(kHeatBrighter) + swatch(kHeatMuchBrighter) +
         "orange to red: yours is brighter, redder the further beyond the tolerance\n&nbsp; " +
         swatch(kHeatDarker) + swatch(kHeatMuchDarker) + "light to deep blue: yours is darker\n&nbsp; " +
         swatch(kHeatNonFinite) + "white: NaN or infinity\n&nbsp; " + swatch(kHeatMisplaced) +
         "purple: the object covers different pixels.</p>\n<p>Each term is also rendered alone, with the "
         "other terms switched off, so a wrong term shows by itself.</p>\n</section>\n";
}

std::string submission_page(const Report& report, const PageFiles& files) {
  std::size_t wrong = 0;
  for (const TermReport& term : report.terms) wrong += term.status == TermStatus::wrong ? 1 : 0;
  std::ostringstream body;
  const bool passed = report.verdict == Verdict::pass;
  body << "<header class=\"banner" << (passed ? " pass" : "") << "\" data-verdict=\""
       << verdict_name(report.verdict) << "\">\n<h1 class=\"verdict\">" << esc(headline(report, wrong))
       << "</h1>\n<div class=\"score\">Score " << number(report.score) << " of "
       << number(report.max_score, "%.0f") << "</div>\n<div class=\"meta\">Task <b>" << esc(report.task)
       << "</b>, " << esc(report.submission) << "</div>\n</header>\n<main>\n";
  if (!report.terms.empty()) {
    body << "<section id=\"terms\">\n<h2>Terms</h2>\n<ul class=\"terms\">\n";
    const std::vector<double> credits = term_credits(report);
    for (std::size_t i = 0; i < report.terms.size(); ++i) {
      const TermReport& term = report.terms[i];
      body << "<li data-term=\"" << spec::term_name(term.term) << "\">" << spec::term_name(term.term)
           << ": <span class=\"status-" << term_status_name(term.status) << "\">"
           << term_status_name(term.status) << "</span>";
      // Under partial credit, what a wrong term still earns, and why (as the text report says it).
      if (report.score_rule.credit == spec::Credit::partial && term.status == TermStatus::wrong && term.weight > 0)
        body << " <span class=\"credit\">(" << esc(credit_text(report, term, credits[i])) << ")</span>";
      body << "</li>\n";
    }
    body << "</ul>\n</section>\n";
  }
  body << diagnostics_section(report) << findings_section(report, files);
  if (!report.imaged_setups.empty()) body << gallery_section(report, files) << legend();
  body << "<footer>";
  if (report.verdict == Verdict::pass || report.verdict == Verdict::fail) {
    body << "Rendered by " << esc(report.renderer) << " at " << report.resolution << " x "
         << report.resolution << " pixels";
    std::set<int> others;
    for (const SceneReport& scene : report.scenes)
      if (scene.resolution > 0 && scene.resolution != report.resolution) others.insert(scene.resolution);
    for (auto it = others.begin(); it != others.end(); ++it)
      body << (it == others.begin() ? " (some scenes at " : ", ") << *it << " x " << *it;
    body << (others.empty() ? ". " : "). ");
  }
  // For disputes: which grader, and the command that grades the same files again.
  body << "Graded by grader " << GRADER_VERSION << " with task " << esc(report.task);
  if (!report.task_digest.empty())
    body << " (digest <code>" << esc(report.task_digest.substr(0, 16)) << "</code>)";
  body << "; again with <code>" << esc(reproduce_command(report)) << "</code>.</footer>\n";
  body << "</main>\n";
  return page(report.task + ": " + verdict_name(report.verdict), body.str(), kReportScript);
}

}  // namespace

std::string submission_html(const Report& report) { return submission_page(report, PageFiles{}); }

std::string submission_html(const Report& report, const MemoryFiles& files) {
  return submission_page(report, PageFiles{&files});
}

std::string class_index_html(const spec::Task& task, const std::vector<StudentRow>& rows) {
  const ClassFigures figures = class_figures(rows);
  std::ostringstream body;
  body << "<header class=\"banner class\">\n<h1 class=\"verdict\">"
       << esc(task.title.empty() ? task.name : task.title) << "</h1>\n<div class=\"meta\">" << rows.size()
       << (rows.size() == 1 ? " student" : " students");
  for (const auto& [verdict, count] : figures.verdicts) body << ", " << count << " " << esc(verdict);
  if (figures.median)
    body << "; median score " << number(*figures.median) << " of " << number(figures.max_score, "%.0f");
  body << "</div>\n</header>\n<main>\n<section id=\"common\">\n<h2>Most common mistakes</h2>\n";
  if (figures.common.empty()) {
    body << "<p>No mistakes: every student passed.</p>\n";
  } else {
    body
        << "<table class=\"data\">\n<thead><tr><th>Students</th><th>Share</th><th>What</th><th>Code</th></tr>"
           "</thead>\n<tbody>\n";
    for (const ClassFigures::Common& common : figures.common) {
      const std::string code = code_name(common.code);
      // In words: the library mistake's message, else the code's sentence; the code beside it.
      std::string what = code_sentence(common.code);
      for (const spec::Mistake& mistake : task.mistakes)
        if (mistake.code == code) what = mistake.message;
      if (what.empty()) what = "A finding the grader has no sentence for.";
      const double share = common.share;
      // The bar on a track of the whole class, so that its length reads at a glance.
      body << "<tr><td>" << common.students
           << "</td><td><span class=\"track\" role=\"img\" aria-label=\"" << number(100 * share, "%.0f")
           << "% of the class\"><span class=\"bar\" style=\"width:" << number(100 * share, "%.1f")
           << "%\"></span></span> " << number(100 * share, "%.0f") << "%</td><td>" << esc(what)
           << "</td><td><code>" << esc(code) << "</code></td></tr>\n";
    }
    body << "</tbody></table>\n";
  }
  // The headers become sort buttons by the script; without it they stay plain headers.
  body << "</section>\n<section>\n<h2>Students</h2>\n<table class=\"data\" id=\"students\">\n<thead><tr>"
       << "<th data-key=\"student\">Student</th><th data-key=\"verdict\">Verdict</th>"
       << "<th data-key=\"score\" data-type=\"number\">Score</th>"
       << "<th>Wrong terms</th><th>Findings</th></tr></thead>\n<tbody>\n";
  for (const StudentRow& row : rows) {
    const std::string wrong = spelled_terms(row.wrong, ", "), codes = spelled_codes(row.codes);
    const std::string verdict = verdict_name(row.verdict);
    // pass and fail are the student's lighting; any other verdict (it did not compile, link or
    // run) is another colour, and its first message is in the findings cell.
    const char* status = row.verdict == Verdict::pass ? "ok" : row.verdict == Verdict::fail ? "wrong" : "error";
    body << "<tr><td data-value=\"" << esc(row.student) << "\"><a href=\"" << esc(url_segment(row.student))
         << (row.has_html ? "/report.html" : "/report.json") << "\">" << esc(row.student)
         << "</a></td><td data-value=\"" << static_cast<int>(row.verdict) << "-" << esc(verdict)
         << "\" class=\"status-" << status << "\">" << esc(verdict) << "</td><td class=\"score\" data-value=\""
         << number(row.score, "%.4f") << "\">" << number(row.score) << " / " << number(row.max_score, "%.0f")
         << "</td><td>" << esc(wrong) << "</td><td>";
    if (!codes.empty()) body << "<code>" << esc(codes) << "</code>";
    if (!row.problem.empty()) body << (codes.empty() ? "" : "<br>") << "<span class=\"problem\">" << esc(row.problem) << "</span>";
    body << "</td></tr>\n";
  }
  body << "</tbody></table>\n<noscript><p class=\"needs-script\">Sorting the table by a column needs "
          "JavaScript; without it the students are in the order of their folders' names.</p></noscript>\n"
          "</section>\n</main>\n";
  return page(task.name + ": class report", body.str(), kSortScript);
}

}  // namespace grader::report
