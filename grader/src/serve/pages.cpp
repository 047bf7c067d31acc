#include "serve/pages.h"

#include <sstream>

#include <nlohmann/json.hpp>

#include "report/markup.h"

namespace grader::serve {
namespace {

using report::escape_markup;

// What every page starts with: its title, the viewport of a phone, and one style sheet.
std::string head(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         escape_markup(title) +
         "</title>\n<style>\n"
         "body{font:16px/1.5 system-ui,sans-serif;margin:0 auto;max-width:72rem;padding:1rem;color:#1a1a1a}\n"
         "h1{font-size:1.5rem;line-height:1.25}\n"
         "a{color:#0645ad}\n"
         ":focus-visible{outline:3px solid #d97706;outline-offset:2px}\n"
         "ul.tasks li{margin:.4rem 0}\n"
         "form{display:grid;gap:1rem;max-width:40rem}\n"
         ".drop{border:2px dashed #666;border-radius:.5rem;padding:1rem;display:grid;gap:.75rem}\n"
         // One column that may be narrower than a file input's own width: else the input widens
         // the form and its box past a phone's screen.
         "form,.drop{grid-template-columns:minmax(0,1fr)}\n"
         ".drop.over{background:#fef3c7;border-color:#d97706}\n"
         "label{font-weight:600;display:block}\n"
         // Controls at least 44 px high, big enough to tap (WCAG 2.5.5), the file input's button too.
         "input[type=file],input[type=password]{font:inherit;max-width:100%;min-height:44px}\n"
         "input[type=file]::file-selector-button{font:inherit;min-height:44px;padding:.25rem 1rem;"
         "margin-right:.75rem}\n"
         "button{font:inherit;padding:.5rem 1.25rem;border-radius:.375rem;border:1px solid #1e3a8a;"
         "background:#1e40af;color:#fff;justify-self:start;min-height:44px}\n"
         "button[disabled]{opacity:.6}\n"
         ".hint{color:#444;font-size:.9rem;font-weight:400}\n"
         "#status{min-height:1.5rem}\n#status.error{color:#b91c1c;font-weight:600}\n"
         "#result[hidden]{display:none}\n"
         "iframe{width:100%;height:80vh;border:1px solid #999;border-radius:.375rem}\n"
         "</style>\n</head>\n<body>\n";
}

}  // namespace

std::string index_page(const std::vector<TaskEntry>& tasks) {
  std::ostringstream out;
  out << head("Check your shaders") << "<main>\n<h1>Check your shaders</h1>\n"
      << "<p>Choose your assignment, give it your two shader files, and read what the grader says about "
         "each lighting term.</p>\n<ul class=\"tasks\">\n";
  for (const TaskEntry& t : tasks)
    out << "<li><a href=\"tasks/" << escape_markup(report::url_segment(t.name)) << "\">"
        << escape_markup(t.title.empty() ? t.name : t.title) << "</a></li>\n";
  out << "</ul>\n</main>\n</body>\n</html>\n";
  return out.str();
}

std::string task_page(const TaskEntry& t, bool password, std::size_t max_upload_bytes,
                      std::size_t max_file_bytes) {
  const std::string title = t.title.empty() ? t.name : t.title;
  const auto names = [](const std::vector<std::string>& list) {
    std::string text;
    for (std::size_t i = 0; i < list.size(); ++i)
      text += (i == 0 ? "" : i + 1 == list.size() ? " or " : ", ") + list[i];
    return text;
  };
  // What the script needs of the task, as JSON (escaped for a script element: no "</").
  nlohmann::json data = {{"name", t.name},
                         {"vertex", t.vertex_names},
                         {"fragment", t.fragment_names},
                         {"password", password},
                         {"maxBytes", max_upload_bytes},
                         {"maxFileBytes", max_file_bytes}};
  std::string json = data.dump(-1, ' ', true);
  for (std::size_t at = 0; (at = json.find('<', at)) != std::string::npos;) json.replace(at, 1, "\\u003c");
  std::ostringstream out;
  out << head(title + " - check your shaders") << "<main>\n<p><a href=\"../\">All assignments</a></p>\n"
      << "<h1>" << escape_markup(title) << "</h1>\n"
      << "<form id=\"check\" novalidate>\n";
  if (password)
    out << "<div><label for=\"password\">Course password</label>"
           "<input type=\"password\" id=\"password\" autocomplete=\"current-password\" required>"
           "<span class=\"hint\"> (from your instructor; kept for this tab only)</span></div>\n";
  out << "<div class=\"drop\" id=\"drop\">\n"
      << "<p class=\"hint\" id=\"drop-hint\">Choose your two files below, or drop both here at once.</p>\n"
      << "<div><label for=\"vertex\">Vertex shader <span class=\"hint\">(" << escape_markup(names(t.vertex_names))
      << ")</span></label><input type=\"file\" id=\"vertex\" name=\"vertex\" required "
         "aria-describedby=\"drop-hint\"></div>\n"
      << "<div><label for=\"fragment\">Fragment shader <span class=\"hint\">("
      << escape_markup(names(t.fragment_names))
      << ")</span></label><input type=\"file\" id=\"fragment\" name=\"fragment\" required "
         "aria-describedby=\"drop-hint\"></div>\n"
      << "</div>\n<button type=\"submit\" id=\"send\">Check my shaders</button>\n</form>\n"
      << "<p id=\"status\" role=\"status\" aria-live=\"polite\"></p>\n"
      << "<section id=\"result\" hidden aria-labelledby=\"result-title\">\n"
      << "<h2 id=\"result-title\">Report</h2>\n<p id=\"summary\"></p>\n"
      << "<p><a id=\"json\" download=\"report.json\" href=\"#\">Download the report as JSON</a></p>\n"
      << "<iframe id=\"report\" title=\"The grader's report on your shaders\" sandbox=\"allow-scripts\" "
         "referrerpolicy=\"no-referrer\"></iframe>\n</section>\n</main>\n"
      << "<script id=\"task\" type=\"application/json\">" << json << "</script>\n"
      << R"JS(<script>
(() => {
  const task = JSON.parse(document.getElementById('task').textContent);
  const form = document.getElementById('check');
  const status = document.getElementById('status');
  const send = document.getElementById('send');
  const inputs = {vertex: document.getElementById('vertex'), fragment: document.getElementById('fragment')};
  const password = document.getElementById('password');
  const key = 'grader-password';
  if (password) password.value = sessionStorage.getItem(key) || '';
  const say = (text, error) => { status.textContent = text; status.className = error ? 'error' : ''; };
  // Which input a dropped file belongs to: its name as the task names it, else the stage its
  // name suggests (vert, frag).
  const stageOf = (file) => {
    const name = file.name.toLowerCase();
    for (const stage of ['vertex', 'fragment'])
      if (task[stage].some((n) => n.toLowerCase() === name)) return stage;
    if (/vert|\.vs$/.test(name)) return 'vertex';
    if (/frag|\.fs$/.test(name)) return 'fragment';
    return null;
  };
  const drop = document.getElementById('drop');
  ['dragenter', 'dragover'].forEach((t) => drop.addEventListener(t, (e) => {
    e.preventDefault(); drop.classList.add('over');
  }));
  ['dragleave', 'drop'].forEach((t) => drop.addEventListener(t, () => drop.classList.remove('over')));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    const files = [...e.dataTransfer.files];
    const left = [];
    for (const file of files) {
      const stage = stageOf(file);
      if (stage) { const dt = new DataTransfer(); dt.items.add(file); inputs[stage].files = dt.files; }
      else left.push(file.name);
    }
    say(left.length ? 'Not sure which shader ' + left.join(', ') + ' is: choose it with the buttons.'
                    : 'Files taken: press "Check my shaders".', left.length > 0);
  });
  form.addEventListener('submit', async (e) => {
    e.preventDefault();
    for (const stage of ['vertex', 'fragment'])
      if (!inputs[stage].files.length) {
        say('Choose your ' + stage + ' shader first.', true); inputs[stage].focus(); return;
      }
    for (const stage of ['vertex', 'fragment']) {
      const file = inputs[stage].files[0];
      if (file.size > task.maxFileBytes) {
        say(file.name + ' is ' + Math.ceil(file.size / 1024) + ' KiB; a shader file may be at most ' +
            Math.floor(task.maxFileBytes / 1024) + ' KiB.', true);
        inputs[stage].focus();
        return;
      }
    }
    const size = inputs.vertex.files[0].size + inputs.fragment.files[0].size;
    if (size > task.maxBytes) {
      say('These files are ' + Math.ceil(size / 1024) + ' KiB together; the server takes at most ' +
          Math.floor(task.maxBytes / 1024) + ' KiB.', true);
      return;
    }
    const headers = {};
    if (password) {
      if (!password.value) { say('Enter the course password first.', true); password.focus(); return; }
      sessionStorage.setItem(key, password.value);
      headers.Authorization = 'Bearer ' + password.value;
    }
    const body = new FormData();
    body.append('vertex', inputs.vertex.files[0], inputs.vertex.files[0].name);
    body.append('fragment', inputs.fragment.files[0], inputs.fragment.files[0].name);
    send.disabled = true;
    say('Checking your shaders…');
    try {
      const answer = await fetch('../api/check/' + encodeURIComponent(task.name) + '?with=html',
                                 {method: 'POST', body, headers});
      const data = await answer.json().catch(() => ({error: 'The server sent an answer that is not JSON.'}));
      if (!answer.ok) {
        const retry = answer.headers.get('Retry-After');
        say((data.error || 'The server refused the check (' + answer.status + ').') +
            (retry ? ' Try again in ' + retry + ' s.' : ''), true);
        return;
      }
      const r = data.report;
      document.getElementById('summary').textContent = 'Verdict: ' + r.verdict +
          (typeof r.score === 'number' ? ', score ' + r.score + ' of ' + r.max_score : '') + '.';
      const link = document.getElementById('json');
      if (link.href.startsWith('blob:')) URL.revokeObjectURL(link.href);
      link.href = URL.createObjectURL(new Blob([JSON.stringify(r, null, 2)], {type: 'application/json'}));
      document.getElementById('report').srcdoc = data.html;
      document.getElementById('result').hidden = false;
      say('Checked: the report is below.');
      document.getElementById('result-title').focus();
    } catch (err) {
      say('The server could not be reached: ' + err.message, true);
    } finally {
      send.disabled = false;
    }
  });
  document.getElementById('result-title').tabIndex = -1;
})();
</script>
</body>
</html>
)JS";
  return out.str();
}

}  // namespace grader::serve
