// `grader serve`'s pages in a real browser, as a student uses them: headless Chromium (Debian's
// `chromium`, installed by scripts/setup-deps --for-tests) opens the server's pages over HTTP,
// and the test drives it through the Chrome DevTools Protocol on a pipe, as a person would:
// files given to the file inputs (not a request made by hand), the button clicked or pressed
// with the keyboard, the report read in its sandboxed frame. Each page also passes axe-core
// (the same rules as browser_test.cpp), fits a phone's width, and writes no error to its
// console (a script's exception or a Content-Security-Policy violation shows up there).
// --dump-dom, which browser_test.cpp uses, cannot give a file input its files nor reach into a
// page of another origin: hence the protocol, with a small client of its own below.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <functional>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "checks/samples.h"
#include "e2e/browser/chromium.h"
#include "support/serve_process.h"
#include "support/temp_folder.h"

extern char** environ;

namespace grader::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// Every wait ends within this: a page or a server that never answers fails the test, it does
// not hang it.
constexpr std::chrono::seconds kWait{30};

// What goes wrong while a test drives the browser is thrown; GoogleTest reports it as the
// test's failure, and the destructors stop Chromium and the server all the same.
[[noreturn]] void fail(const std::string& why) { throw std::runtime_error(why); }

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A file descriptor, closed when this goes.
struct Fd {
  int fd = -1;
  explicit Fd(int f = -1) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

// A pipe, both ends close-on-exec and numbered 10 or more, so that a child's dup2 of one end
// onto 3 or 4 can never overwrite the other before it is copied.
std::pair<int, int> make_pipe() {
  int ends[2];
  if (::pipe2(ends, O_CLOEXEC) != 0) fail(std::string("pipe: ") + std::strerror(errno));
  const auto high = [](int fd) {
    const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 10);
    ::close(fd);
    return moved;
  };
  return {high(ends[0]), high(ends[1])};
}

// Appends what `fd` has to `into`, waiting until `deadline`; false at its end (the writer closed
// it or died). Throws when nothing came in time, saying what it waited for.
bool read_more(int fd, std::string& into, Clock::time_point deadline, const std::string& waiting_for) {
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) fail("nothing came within " + std::to_string(kWait.count()) + " s: " + waiting_for);
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left));
    if (ready < 0 && errno != EINTR) fail(std::string("poll: ") + std::strerror(errno));
    if (ready <= 0) continue;
    char buffer[65536];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    into.append(buffer, static_cast<std::size_t>(n));
    return true;
  }
}

// A process the test started, in a process group of its own (Chromium starts
// more), stopped when this goes, whether the test passed or not: SIGTERM, and at most 10 s
// later SIGKILL to the whole group. `fds`: (a descriptor of ours, its number in the child); the
// child's standard output and error go to `log`, unless `fds` gives it another standard output.
class Child {
 public:
  Child(std::vector<std::string> argv, const std::vector<std::pair<int, int>>& fds, const fs::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    for (const auto& [ours, theirs] : fds) posix_spawn_file_actions_adddup2(&actions, ours, theirs);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t defaults;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGPIPE);  // ignored here (see Browser), not in the child
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    posix_spawnattr_setpgroup(&attributes, 0);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
    std::vector<char*> args;
    for (std::string& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args[0], &actions, &attributes, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (rc != 0) fail("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  // How it ended ("exit status 1", "killed by signal 11"), or "" while it runs.
  std::string ended() const {
    siginfo_t info{};
    if (::waitid(P_PID, pid_, &info, WEXITED | WNOHANG | WNOWAIT) != 0 || info.si_pid != pid_) return "";
    return info.si_code == CLD_EXITED ? "exit status " + std::to_string(info.si_status)
                                      : "killed by signal " + std::to_string(info.si_status);
  }
  ~Child() {
    ::kill(pid_, SIGTERM);
    // ended() leaves it a zombie, which keeps its group's number from being reused below.
    for (int i = 0; i < 100 && ended().empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ::kill(-pid_, SIGKILL);  // what it started and left behind, or itself if SIGTERM did not stop it
    ::waitpid(pid_, nullptr, 0);
  }

 private:
  pid_t pid_ = -1;
};

// Headless Chromium, driven through the DevTools protocol on a pipe (--remote-debugging-pipe):
// it reads our messages on its fd 3 and writes its answers and events on its fd 4, each one
// JSON text ended by a NUL byte. A message to a page or a frame names its session.
class Browser {
 public:
  Browser(const std::string& chromium, const fs::path& scratch) {
    const auto [their_in, our_out] = make_pipe();
    Fd theirs_in(their_in);
    to_.fd = our_out;
    const auto [our_in, their_out] = make_pipe();
    Fd theirs_out(their_out);
    from_.fd = our_in;
    process_.emplace(std::vector<std::string>{chromium, "--headless", "--no-sandbox", "--disable-gpu",
                                              "--disable-background-networking", "--disable-component-update",
                                              "--disable-sync", "--disable-quic", "--disable-dev-shm-usage",
                                              "--no-first-run", "--no-default-browser-check",
                                              "--remote-debugging-pipe",
                                              "--user-data-dir=" + (scratch / "profile").string(), "about:blank"},
                     std::vector<std::pair<int, int>>{{their_in, 3}, {their_out, 4}}, scratch / "chromium.log");
  }

  // Sends `method` and returns its result; the events that come meanwhile are kept. Throws on
  // an error answer, or when none comes in time.
  json call(const std::string& method, const json& params = json::object(), const std::string& session = "") {
    const int id = send(method, params, session);
    const auto deadline = Clock::now() + kWait;
    for (;;) {
      json message = next(deadline, "the answer to " + method);
      if (message.value("id", 0) != id) continue;
      if (message.contains("error")) fail(method + " failed: " + message["error"].dump());
      return message["result"];
    }
  }

  // The first event `method` of `session` (that passes `test`) not waited for yet: one that came
  // already, else the next to come.
  json wait_for(const std::string& session, const std::string& method,
                const std::function<bool(const json&)>& test = nullptr) {
    const auto fits = [&](const json& e) {
      return e["method"] == method && e.value("sessionId", "") == session && (!test || test(e["params"]));
    };
    if (auto found = std::ranges::find_if(unclaimed_, fits); found != unclaimed_.end()) {
      json event = *found;
      unclaimed_.erase(found);
      return event["params"];
    }
    const auto deadline = Clock::now() + kWait;
    for (;;) {
      json message = next(deadline, "the event " + method);
      if (message.contains("method") && fits(message)) {
        unclaimed_.pop_back();
        return message["params"];
      }
    }
  }

  // What every page and frame wrote as an error so far: console.error and console.assert, the
  // browser's own error entries (a resource that did not load, a CSP violation) and uncaught
  // exceptions.
  std::vector<std::string> errors() const {
    std::vector<std::string> found;
    for (const json& e : events_) {
      const json& p = e["params"];
      if (e["method"] == "Runtime.consoleAPICalled" && (p["type"] == "error" || p["type"] == "assert")) {
        std::string text = "console." + p["type"].get<std::string>() + ":";
        for (const json& a : p["args"]) text += " " + (a.contains("value") ? a["value"].dump() : a.value("description", ""));
        found.push_back(text);
      } else if (e["method"] == "Log.entryAdded" && p["entry"]["level"] == "error") {
        found.push_back(p["entry"].value("text", "") + " (" + p["entry"].value("url", "") + ")");
      } else if (e["method"] == "Runtime.exceptionThrown") {
        const json& d = p["exceptionDetails"];
        found.push_back("uncaught: " + (d.contains("exception") ? d["exception"].value("description", "")
                                                                 : d.value("text", "")));
      }
    }
    return found;
  }

 private:
  int send(const std::string& method, const json& params, const std::string& session) {
    json message = {{"id", ++last_id_}, {"method", method}, {"params", params}};
    if (!session.empty()) message["sessionId"] = session;
    std::string text = message.dump();
    text.push_back('\0');
    for (std::size_t at = 0; at < text.size();) {
      const ssize_t n = ::write(to_.fd, text.data() + at, text.size() - at);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail("Chromium does not read its DevTools pipe any more (see chromium.log)");
      at += static_cast<std::size_t>(n);
    }
    return last_id_;
  }

  // The next message from Chromium. An event is kept (events_, unclaimed_). A frame that runs in
  // a process of its own (the report's sandboxed frame does) attaches as a target of its own:
  // its console and errors are turned on at once (Runtime.enable and Log.enable also report
  // what came before them), and if it waits for that, it is let go on.
  json next(Clock::time_point deadline, const std::string& waiting_for) {
    std::size_t end;
    while ((end = buffer_.find('\0')) == std::string::npos)
      if (!read_more(from_.fd, buffer_, deadline, waiting_for))
        fail("Chromium closed its DevTools pipe (it died? see chromium.log) while waiting for " + waiting_for);
    json message = json::parse(buffer_.substr(0, end));
    buffer_.erase(0, end + 1);
    if (message.contains("method")) {
      events_.push_back(message);
      unclaimed_.push_back(message);
      if (message["method"] == "Target.attachedToTarget" && message.contains("sessionId")) {
        const json& attached = message["params"];
        const std::string session = attached["sessionId"];
        send("Runtime.enable", json::object(), session);  // their answers are not waited for
        send("Log.enable", json::object(), session);
        if (attached.value("waitingForDebugger", false)) send("Runtime.runIfWaitingForDebugger", json::object(), session);
      }
    }
    return message;
  }

  // While it runs, a write to a Chromium that died fails (and says so); it does not kill the test.
  struct IgnoreSigpipe {
    void (*before)(int) = std::signal(SIGPIPE, SIG_IGN);
    ~IgnoreSigpipe() { std::signal(SIGPIPE, before); }
  } sigpipe_;
  Fd to_, from_;  // declared before the process: closed after it stopped
  std::optional<Child> process_;
  std::string buffer_;
  int last_id_ = 0;
  std::vector<json> events_, unclaimed_;
};

// A page of that browser, or the report's frame in it: its session, and what a test does there.
struct Tab {
  Browser& browser;
  std::string session;

  // A new page, its events on, and its frames that run in a process of their own attached.
  static Tab open(Browser& browser) {
    const json target = browser.call("Target.createTarget", {{"url", "about:blank"}});
    const json attached = browser.call("Target.attachToTarget", {{"targetId", target["targetId"]}, {"flatten", true}});
    Tab tab{browser, attached["sessionId"].get<std::string>()};
    for (const char* method : {"Page.enable", "Runtime.enable", "Log.enable"}) tab.call(method);
    tab.call("Target.setAutoAttach", {{"autoAttach", true}, {"waitForDebuggerOnStart", true}, {"flatten", true}});
    return tab;
  }

  json call(const std::string& method, const json& params = json::object()) {
    return browser.call(method, params, session);
  }
  void wait_for_load() { browser.wait_for(session, "Page.loadEventFired"); }
  void go(const std::string& url) {
    const json navigated = call("Page.navigate", {{"url", url}});
    if (navigated.contains("errorText")) fail("cannot open " + url + ": " + navigated["errorText"].dump());
    wait_for_load();
  }

  // The value of a JavaScript expression (a promise's once it settles); throws on an exception.
  json eval(const std::string& expression) {
    const json r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}});
    if (r.contains("exceptionDetails"))
      fail("the page threw on " + expression.substr(0, 200) + ": " +
           r["exceptionDetails"].value("exception", json::object()).value("description", r["exceptionDetails"].dump()));
    return r["result"].value("value", json());
  }
  // Waits until `condition` (JavaScript) is true; throws, naming `what`, if it is not in time.
  void until(const std::string& condition, const std::string& what) {
    const auto deadline = Clock::now() + kWait;
    while (eval("!!(" + condition + ")") != true) {
      if (Clock::now() > deadline) fail(what + ": not within " + std::to_string(kWait.count()) + " s");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  // A key pressed and let go, as the keyboard sends it (Enter and Space with their text, which
  // is what makes them press a button).
  static constexpr int kShift = 8;
  void press(const std::string& key, int modifiers = 0) {
    struct Key {
      const char *key, *code;
      int number;
      const char* text;
    };
    static constexpr Key keys[] = {{"Tab", "Tab", 9, ""}, {"Enter", "Enter", 13, "\r"}, {" ", "Space", 32, " "}};
    const Key* k = std::ranges::find_if(keys, [&](const Key& candidate) { return candidate.key == key; });
    if (k == std::end(keys)) fail("no such key here: " + key);
    json event = {{"type", "keyDown"}, {"key", k->key}, {"code", k->code}, {"windowsVirtualKeyCode", k->number},
                  {"modifiers", modifiers}};
    if (*k->text) event["text"] = k->text;
    call("Input.dispatchKeyEvent", event);
    event["type"] = "keyUp";
    event.erase("text");
    call("Input.dispatchKeyEvent", event);
  }

  // Gives the file input `id` a file, as choosing it in the file dialog does.
  void set_file(const std::string& id, const fs::path& file) {
    const json input = call("Runtime.evaluate", {{"expression", "document.getElementById('" + id + "')"}});
    if (!input["result"].contains("objectId")) fail("the page has no #" + id);
    call("DOM.setFileInputFiles", {{"files", {fs::absolute(file).string()}}, {"objectId", input["result"]["objectId"]}});
  }

  // The report's sandboxed frame, once its document has loaded. Without allow-same-origin its
  // document has an origin of its own, which Chromium runs in a process of its own: so it is a
  // target of its own (Page.getFrameTree of the page does not list it), attached by
  // Target.setAutoAttach, and its session is where it is evaluated.
  Tab report_frame() {
    const json attached = browser.wait_for(session, "Target.attachedToTarget", [](const json& p) {
      return p["targetInfo"]["type"] == "iframe" && p["targetInfo"]["url"] == "about:srcdoc";
    });
    Tab frame{browser, attached["sessionId"].get<std::string>()};
    frame.until("document.readyState === 'complete' && document.querySelector('header.banner')",
                "the report in its frame");
    return frame;
  }

  // axe-core's violations on this document (an empty array when there are none); a frame in it
  // is not looked into (the report's frame is checked on its own). Its script goes in through
  // Runtime.evaluate, which the page's CSP does not stop: no Page.setBypassCSP, so that a
  // violation of the page's own policy still shows as an error.
  json axe() {
    const std::string script = file_text(axe_core());
    if (script.empty()) fail("axe-core is not at " + axe_core().string() + ": run scripts/setup-deps --for-tests");
    eval(script + "\n;true");
    return eval("axe.run(document, {iframes: false, " + std::string(kAxeRules) + "}).then(" + kAxeViolations + ")");
  }
};

// A sample of phong as its expect.toml describes it.
runner::Sample phong_sample(const std::string& name) {
  auto samples = runner::find_samples(GRADER_SOURCE_DIR "/submissions");
  if (!samples) fail(format_problem(samples.error()));
  for (runner::Sample& s : *samples)
    if (s.task == "phong" && s.name == name) return s;
  fail("no sample phong/" + name);
}

// What has the focus, as a student would name it: its id, else its tag and text.
constexpr const char* kFocused =
    "(e => e.id || e.tagName.toLowerCase() + ': ' + e.textContent.trim())(document.activeElement)";

class ServePageTest : public support::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
#ifndef GRADER_HAVE_SERVE
    GTEST_SKIP() << "this grader is built without grader serve (GRADER_SERVE=OFF)";
#endif
    const std::string chromium = find_chromium();
    ASSERT_FALSE(chromium.empty()) << kNoChromium;
    // phong, one worker, nothing cached: what it says goes to serve.log in the test's folder.
    server_.emplace(std::vector<std::string>{"phong", "--workers", "1", "--no-cache"}, (dir_ / "serve.log").string());
    ASSERT_TRUE(server_->wait_ready(static_cast<double>(kWait.count())))
        << "grader serve did not say it was ready: " << server_->log();
    browser_.emplace(chromium, dir_);
    tab_.emplace(Tab::open(*browser_));
  }
  // Whatever the test did, no page or frame wrote an error to its console; then Chromium and the
  // server are stopped before their folder goes.
  void TearDown() override {
    if (browser_) {
      EXPECT_NO_THROW(browser_->call("Browser.getVersion"));  // a round trip: what was written by now has come
      EXPECT_EQ(browser_->errors(), std::vector<std::string>{}) << "errors in the console";
    }
    if (HasFailure() && server_)
      std::cerr << "grader serve's output:\n"
                << server_->log() << (server_->exited() ? "(it had ended)" : "(still running)") << "\n";
    tab_.reset();
    browser_.reset();
    server_.reset();
    TempFolderTest::TearDown();
  }

  // Gives the task page's two inputs a submission folder's files.
  void choose(const fs::path& folder) {
    tab_->set_file("vertex", folder / "phong_vert.glsl");
    tab_->set_file("fragment", folder / "phong_frag.glsl");
  }
  // Sends them with the page's button, and waits until the report is shown.
  void check(const fs::path& folder) {
    choose(folder);
    tab_->eval("document.getElementById('send').click()");
    wait_for_report();
  }
  // Waits until the page shows a report; fails at once, with what it said, if it shows an error.
  void wait_for_report() {
    tab_->until("document.getElementById('result').getClientRects().length > 0 || "
                "document.getElementById('status').className === 'error'",
                "the report shown");
    if (tab_->eval("document.getElementById('status').className") == "error")
      fail("the page said: " + tab_->eval("document.getElementById('status').textContent").get<std::string>());
  }

  std::optional<support::ServeProcess> server_;
  std::optional<Browser> browser_;
  std::optional<Tab> tab_;
};

TEST_F(ServePageTest, AnUploadThroughTheFileInputsShowsTheReport) {
  const runner::Sample sample = phong_sample("mistake-reflect-wrong-sign");
  ASSERT_EQ(sample.verdict, Verdict::fail);
  ASSERT_TRUE(sample.codes.has_value());
  Tab& tab = *tab_;
  tab.go(server_->url("/tasks/phong"));
  EXPECT_EQ(tab.eval("document.getElementById('result').hidden"), true) << "no report before a check";
  choose(sample.folder);
  EXPECT_EQ(tab.eval("[...document.querySelectorAll('input[type=file]')].map(i => i.files[0].name)"),
            json({"phong_vert.glsl", "phong_frag.glsl"}));
  tab.eval("document.getElementById('send').click()");
  wait_for_report();
  const json page = tab.eval(R"js(({
    summary: document.getElementById('summary').textContent,
    status: document.getElementById('status').textContent,
    status_class: document.getElementById('status').className,
    json: document.getElementById('json').href,
    download: document.getElementById('json').getAttribute('download'),
    srcdoc: document.getElementById('report').srcdoc,
    sandbox: document.getElementById('report').getAttribute('sandbox'),
    focused: document.activeElement.id,
    button_off: document.getElementById('send').disabled,
  }))js");
  // The verdict of the sample's expect.toml, with the score out of the task's.
  EXPECT_TRUE(std::regex_match(page["summary"].get<std::string>(),
                               std::regex("Verdict: " + std::string(verdict_name(sample.verdict)) +
                                          R"(, score [0-9.]+ of [0-9.]+\.)")))
      << page["summary"];
  EXPECT_EQ(page["status"], "Checked: the report is below.");
  EXPECT_EQ(page["status_class"], "");
  EXPECT_TRUE(page["json"].get<std::string>().starts_with("blob:" + server_->url(""))) << page["json"];
  EXPECT_EQ(page["download"], "report.json");
  EXPECT_NE(page["srcdoc"].get<std::string>().find("<header class=\"banner\" data-verdict=\"fail\">"), std::string::npos)
      << page["srcdoc"].get<std::string>().substr(0, 2000);
  EXPECT_EQ(page["sandbox"], "allow-scripts") << "the report must not reach the page (no allow-same-origin)";
  EXPECT_EQ(page["focused"], "result-title") << "the focus goes to the report's heading";
  EXPECT_EQ(page["button_off"], false) << "the button is usable again";

  // Inside the frame: the report's banner, the first finding names the specular term's mistake,
  // and the frame is on its own (an opaque origin, the page out of its reach).
  Tab frame = tab.report_frame();
  const json report = frame.eval(R"js(({
    verdict: document.querySelector('header.banner').dataset.verdict,
    banner: document.querySelector('header.banner h1').textContent,
    code: document.querySelector('#findings article.finding').dataset.code,
    finding: document.querySelector('#findings article.finding h3').textContent,
    wrong: [...document.querySelectorAll('#terms li')].filter(li => li.querySelector('.status-wrong'))
               .map(li => li.dataset.term),
    origin: origin,
    parent: (() => { try { return parent.document.title; } catch (e) { return 'out of reach'; } })(),
  }))js");
  EXPECT_EQ(report["verdict"], "fail");
  EXPECT_TRUE(report["banner"].get<std::string>().starts_with("Not yet")) << report["banner"];
  EXPECT_EQ(report["code"], *sample.codes->begin());
  EXPECT_TRUE(report["finding"].get<std::string>().starts_with("Specular is wrong")) << report["finding"];
  json wrong = json::array();
  for (spec::Term t : sample.wrong) wrong.push_back(spec::term_name(t));
  EXPECT_EQ(report["wrong"], wrong);
  EXPECT_EQ(report["origin"], "null");
  EXPECT_EQ(report["parent"], "out of reach");
}

// Both files dropped on the page at once, in either order: each goes to the input its name
// fits, and the check goes as with the inputs.
TEST_F(ServePageTest, BothFilesDroppedAtOnceGoToTheirInputsAndAreChecked) {
  const runner::Sample sample = phong_sample("mistake-reflect-wrong-sign");
  Tab& tab = *tab_;
  tab.go(server_->url("/tasks/phong"));
  const json at = tab.eval(R"js((() => {
    const r = document.getElementById('drop').getBoundingClientRect();
    return {x: r.x + r.width / 2, y: r.y + r.height / 2};
  })())js");
  const fs::path folder = sample.folder;
  const json data = {{"items", json::array()},
                     {"files", {fs::absolute(folder / "phong_frag.glsl").string(), fs::absolute(folder / "phong_vert.glsl").string()}},
                     {"dragOperationsMask", 1}};
  for (const char* type : {"dragEnter", "dragOver", "drop"})
    tab.call("Input.dispatchDragEvent", {{"type", type}, {"x", at["x"]}, {"y", at["y"]}, {"data", data}});
  tab.until("document.getElementById('status').textContent.startsWith('Files taken')", "the dropped files taken");
  EXPECT_EQ(tab.eval("[...document.querySelectorAll('input[type=file]')].map(i => i.id + ':' + i.files[0].name)"),
            json({"vertex:phong_vert.glsl", "fragment:phong_frag.glsl"}));
  EXPECT_EQ(tab.eval("document.getElementById('drop').classList.contains('over')"), false) << "the highlight goes";
  tab.eval("document.getElementById('send').click()");
  wait_for_report();
  EXPECT_TRUE(tab.eval("document.getElementById('summary').textContent").get<std::string>().starts_with(
      "Verdict: " + std::string(verdict_name(sample.verdict))));
}

TEST_F(ServePageTest, TheKeyboardAloneReachesTheFilesAndTheButtonAndSends) {
  Tab& tab = *tab_;
  tab.go(server_->url("/tasks/phong"));
  // From the top of the page, Tab by Tab: the way back to the list, then the two inputs and the
  // button in the order a student fills them in, each focus visible (WCAG 2.4.7).
  std::vector<std::string> stops;
  for (int i = 0; i < 4; ++i) {
    tab.press("Tab");
    stops.push_back(tab.eval(kFocused));
    EXPECT_EQ(tab.eval("getComputedStyle(document.activeElement).outlineStyle"), "solid") << stops.back();
  }
  EXPECT_EQ(stops, (std::vector<std::string>{"a: All assignments", "vertex", "fragment", "send"}));
  // Enter on the button with no file: the page's own check, and the focus goes where to fix it.
  tab.press("Enter");
  EXPECT_EQ(tab.eval("document.getElementById('status').textContent"), "Choose your vertex shader first.");
  EXPECT_EQ(tab.eval(kFocused), "vertex");
  // With the files chosen, back on the button by Tab, Space sends them.
  const runner::Sample sample = phong_sample("mistake-reflect-wrong-sign");
  choose(sample.folder);
  tab.press("Tab");
  tab.press("Tab");
  ASSERT_EQ(tab.eval(kFocused), "send");
  tab.press(" ");
  wait_for_report();
  EXPECT_EQ(tab.eval(kFocused), "result-title");
  EXPECT_TRUE(tab.eval("document.getElementById('summary').textContent").get<std::string>().starts_with("Verdict: fail"));
  // Shift+Tab from the report's heading is the button again; Enter checks once more (a new
  // download link is made).
  const json first_link = tab.eval("document.getElementById('json').href");
  tab.press("Tab", Tab::kShift);
  ASSERT_EQ(tab.eval(kFocused), "send");
  tab.press("Enter");
  tab.until("document.getElementById('json').href !== " + first_link.dump(), "a second check after Enter");
  tab.until("document.activeElement.id === 'result-title'", "the focus back on the report");
}

TEST_F(ServePageTest, AxeCoreFindsNoViolationOnTheIndexTheTaskPageOrTheReport) {
  Tab& tab = *tab_;
  tab.go(server_->url("/"));
  EXPECT_EQ(tab.axe(), json::array()) << "the index";
  // The index's link leads to the task's page.
  EXPECT_EQ(tab.eval("[...document.querySelectorAll('ul.tasks a')].map(a => a.getAttribute('href'))"),
            json({"tasks/phong"}));
  tab.eval("document.querySelector('ul.tasks a').click()");
  tab.wait_for_load();
  EXPECT_EQ(tab.eval("location.pathname"), "/tasks/phong");
  EXPECT_EQ(tab.axe(), json::array()) << "the task's page";
  // The page's own error, then the report.
  tab.eval("document.getElementById('send').click()");
  EXPECT_EQ(tab.eval("document.getElementById('status').className"), "error");
  EXPECT_EQ(tab.axe(), json::array()) << "the task's page with an error";
  const runner::Sample sample = phong_sample("mistake-reflect-wrong-sign");
  check(sample.folder);
  EXPECT_EQ(tab.axe(), json::array()) << "the task's page with a report";
  Tab frame = tab.report_frame();
  EXPECT_EQ(frame.axe(), json::array()) << "the report in its frame";
}

// What a phone shows of the task page: the page's width and the room it gives its controls, and
// each control's box.
constexpr const char* kMeasure = R"js((() => {
  const drop = document.getElementById('drop'), style = getComputedStyle(drop);
  const box = (id) => document.getElementById(id).getBoundingClientRect();
  return {
    inner: innerWidth,
    scroll: document.documentElement.scrollWidth,
    room: box('drop').right - parseFloat(style.borderRightWidth) - parseFloat(style.paddingRight),
    report: box('report').right,
    controls: ['vertex', 'fragment', 'send'].map(id => ({id, width: box(id).width, height: box(id).height,
                                                        right: box(id).right})),
  };
})())js";

TEST_F(ServePageTest, OnAPhoneThePageFitsItsWidthAndItsControlsAreBigEnoughToTap) {
  Tab& tab = *tab_;
  const runner::Sample sample = phong_sample("mistake-reflect-wrong-sign");
  // An iPhone 12 to 15 (390 CSS pixels wide), and the narrowest a page must reflow to without
  // scrolling sideways (WCAG 1.4.10: 320).
  for (const auto& [width, height, scale] : {std::tuple{390, 844, 3}, std::tuple{320, 568, 2}}) {
    SCOPED_TRACE(std::to_string(width) + " px wide");
    tab.call("Emulation.setDeviceMetricsOverride",
             {{"width", width}, {"height", height}, {"deviceScaleFactor", scale}, {"mobile", true}});
    tab.go(server_->url("/tasks/phong"));
    // A phone widens its layout to whatever is wider than its screen (and innerWidth with it):
    // so the page's width is held against the phone's, not against innerWidth alone.
    const json phone = tab.eval(kMeasure);
    EXPECT_EQ(phone["inner"], width) << phone.dump();
    EXPECT_LE(phone["scroll"].get<int>(), width) << "the page scrolls sideways: " << phone.dump();
    // Each control at least 44 by 44 CSS pixels (WCAG 2.5.5), and the file inputs inside the box
    // that holds them (the page may fit while they stick out of it).
    for (const json& c : phone["controls"]) {
      EXPECT_GE(c["height"].get<double>(), 44) << c.dump();
      EXPECT_GE(c["width"].get<double>(), 44) << c.dump();
      if (c["id"] != "send") {
        EXPECT_LE(c["right"].get<double>(), phone["room"].get<double>()) << phone.dump();
      }
    }
    // And with the report shown, its frame as wide as the phone at most.
    check(sample.folder);
    const json shown = tab.eval(kMeasure);
    EXPECT_EQ(shown["inner"], width) << shown.dump();
    EXPECT_LE(shown["scroll"].get<int>(), width) << "the page scrolls sideways: " << shown.dump();
    EXPECT_LE(shown["report"].get<double>(), width) << shown.dump();
  }
}

TEST_F(ServePageTest, AMissingOrTooLargeFileIsShownAsAnError) {
  Tab& tab = *tab_;
  tab.go(server_->url("/tasks/phong"));
  constexpr const char* kStatus = R"js(({
    text: document.getElementById('status').textContent,
    error: document.getElementById('status').classList.contains('error'),
    role: document.getElementById('status').getAttribute('role'),
    focused: document.activeElement.id,
    result: !document.getElementById('result').hidden,
  }))js";
  // No file: the page says which to choose, as an error in its status line (a live region: a
  // screen reader says it), and puts the focus on that input.
  tab.eval("document.getElementById('send').click()");
  EXPECT_EQ(tab.eval(kStatus), json({{"text", "Choose your vertex shader first."}, {"error", true}, {"role", "status"},
                                     {"focused", "vertex"}, {"result", false}}));
  const fs::path reference = fs::path(GRADER_SOURCE_DIR) / "reference/phong";
  tab.set_file("vertex", reference / "phong_vert.glsl");
  tab.eval("document.getElementById('send').click()");
  EXPECT_EQ(tab.eval(kStatus), json({{"text", "Choose your fragment shader first."}, {"error", true},
                                     {"role", "status"}, {"focused", "fragment"}, {"result", false}}));
  // A file larger than the server takes (256 KiB a file): said before anything is sent.
  const fs::path large = dir_ / "large";
  fs::create_directories(large);
  std::ofstream(large / "phong_vert.glsl") << file_text(reference / "phong_vert.glsl") << "// "
                                           << std::string(700 << 10, 'x') << "\n";
  fs::copy_file(reference / "phong_frag.glsl", large / "phong_frag.glsl");
  choose(large);
  tab.eval("document.getElementById('send').click()");
  const json too_large = tab.eval(kStatus);
  EXPECT_TRUE(std::regex_match(too_large["text"].get<std::string>(),
                               std::regex(R"(phong_vert\.glsl is 70[0-9] KiB; a shader file may be at most 256 KiB\.)")))
      << too_large["text"];
  EXPECT_EQ(too_large["error"], true);
  EXPECT_EQ(too_large["result"], false);
  EXPECT_EQ(too_large["focused"], "vertex");
  // Put right, the error goes: the reference passes.
  check(reference);
  EXPECT_EQ(tab.eval(kStatus)["error"], false);
  EXPECT_TRUE(tab.eval("document.getElementById('summary').textContent").get<std::string>().starts_with("Verdict: pass"));
}

}  // namespace
}  // namespace grader::testing
