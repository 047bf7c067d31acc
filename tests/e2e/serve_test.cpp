// `grader serve` as a course runs it: the server started as a person starts it, real HTTP
// requests on loopback (libcurl), and what each request gets: the same verdicts as `check` for
// every sample of a task, and for each request it cannot take, its status and a JSON error that
// says why, with the server still serving afterwards.
#ifdef GRADER_HAVE_CURL
#include <sys/socket.h>
#include <netinet/in.h>
#include <arpa/inet.h>

#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include "checks/samples.h"
#include "e2e/command.h"
#include "support/serve_client.h"
#include "support/temp_folder.h"

namespace grader::testing {
namespace {

namespace fs = std::filesystem;
using support::Answer;
using support::Part;
using support::ServeProcess;

const std::string kSource = GRADER_SOURCE_DIR;

std::vector<Part> reference_parts() {
  return support::shader_parts(kSource + "/reference/phong", "phong_vert.glsl", "phong_frag.glsl");
}

// A fragment shader that runs for ever (well past any time limit), otherwise the reference.
std::vector<Part> looping_parts() {
  std::vector<Part> parts = reference_parts();
  std::string& text = parts[1].bytes;
  const auto end = text.rfind('}');
  text.insert(end,
              "  for (int i = 0; i < 100000000; ++i) for (int j = 0; j < 1000; ++j) "
              "fragColor.r += 1e-30 * float(i * j);\n");
  return parts;
}

// The server still answers a check of the reference: a report, verdict pass.
void expect_still_serving(const ServeProcess& server) {
  const Answer a = support::post(server.url("/api/check/phong"), reference_parts());
  ASSERT_EQ(a.status, 200) << a.body << a.error;
  EXPECT_EQ(a.json()["verdict"], "pass");
}

class ServeTest : public support::TempFolderTest {
 protected:
  // A server of phong with `arguments` besides, ready; its log in the test's folder.
  std::unique_ptr<ServeProcess> serve(std::vector<std::string> arguments = {},
                                      const std::vector<std::string>& environment = {}) {
    arguments.insert(arguments.begin(), "phong");
    auto server = std::make_unique<ServeProcess>(arguments, (dir_ / "serve.log").string(), environment);
    EXPECT_TRUE(server->wait_ready()) << server->log();
    return server;
  }
};

// The page's answer: the report and its HTML page, every picture inlined.
TEST_F(ServeTest, ThePagesAnswerHoldsTheReportAndItsPageWithThePicturesInline) {
  auto server = serve();
  const std::string sample = kSource + "/submissions/phong/mistake-reflect-wrong-sign";
  const Answer a = support::post(server->url("/api/check/phong?with=html"),
                                 support::shader_parts(sample, "phong_vert.glsl", "phong_frag.glsl"));
  ASSERT_EQ(a.status, 200) << a.body;
  const nlohmann::json both = a.json();
  EXPECT_EQ(both["report"]["verdict"], "fail");
  const std::string html = both["html"];
  EXPECT_TRUE(html.starts_with("<!doctype html>"));
  EXPECT_NE(html.find("src=\"data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(std::regex_search(html, std::regex(R"re((src|href)="[^"d#][^"]*\.(png|js)")re")), false)
      << "a picture or script named by a path";
  // Asked for JSON alone: the report, no page.
  const Answer json_only = support::post(server->url("/api/check/phong"),
                                         support::shader_parts(sample, "phong_vert.glsl", "phong_frag.glsl"));
  EXPECT_EQ(json_only.json()["verdict"], "fail");
  EXPECT_FALSE(json_only.json().contains("html"));
}

// Two tasks in one worker, checked in turn: each check is judged by its own task's session.
TEST_F(ServeTest, TwoTasksCheckedInTurnByOneWorkerEachGetTheirOwnVerdicts) {
  auto server = serve({"diffuse", "--workers", "1", "--rate", "0"});
  const std::string diffuse = kSource + "/submissions/diffuse";
  for (int round = 0; round < 2; ++round) {
    Answer a = support::post(server->url("/api/check/phong"), reference_parts());
    EXPECT_EQ(a.json()["verdict"], "pass") << a.body;
    a = support::post(server->url("/api/check/diffuse"),
                      support::shader_parts(diffuse + "/mistake-diffuse-not-clamped", "diffuse_vert.glsl",
                                            "diffuse_frag.glsl"));
    EXPECT_EQ(a.json()["verdict"], "fail");
    EXPECT_NE(a.body.find("diffuse.not_clamped"), std::string::npos) << a.body;
    a = support::post(server->url("/api/check/phong"), support::shader_parts(kSource + "/submissions/phong/mistake-reflect-wrong-sign",
                                                                           "phong_vert.glsl", "phong_frag.glsl"));
    EXPECT_EQ(a.json()["verdict"], "fail");
    EXPECT_NE(a.body.find("\"specular\""), std::string::npos);
  }
}

// A task whose reference does not compile: no worker can start; the health check and every
// check say why, and the server stays up.
TEST_F(ServeTest, WhenNoWorkerCanStartTheHealthCheckAndEveryCheckSayWhy) {
  fs::copy(kSource + "/tasks/phong", dir_ / "task", fs::copy_options::recursive);
  fs::copy(kSource + "/tasks/meshes", dir_ / "meshes", fs::copy_options::recursive);  // the task's ../meshes
  fs::copy(kSource + "/reference/phong", dir_ / "reference", fs::copy_options::recursive);
  std::ofstream(dir_ / "reference/phong_frag.glsl", std::ios::app) << "\nthis is not GLSL\n";
  std::string spec = support::file_text((dir_ / "task/task.toml").string());
  spec = std::regex_replace(spec, std::regex(R"(folder = "../../reference/phong")"),
                            "folder = \"" + (dir_ / "reference").string() + "\"");
  std::ofstream(dir_ / "task/task.toml") << spec;
  ServeProcess server({(dir_ / "task").string()}, (dir_ / "serve.log").string());
  Answer health;
  for (int i = 0; i < 200 && !server.exited(); ++i) {
    if (server.port() == 0) server.wait_ready(0.1);
    if (server.port() != 0) {
      health = support::get(server.url("/healthz"));
      if (health.json().contains("trouble")) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(health.status, 503) << health.body << server.log();
  EXPECT_NE(health.json()["trouble"].get<std::string>().find("phong_frag.glsl"), std::string::npos) << health.body;
  const Answer a = support::post(server.url("/api/check/phong"), reference_parts());
  EXPECT_EQ(a.status, 503) << a.body;
  EXPECT_NE(a.json().value("error", "").find("cannot check shaders at the moment"), std::string::npos) << a.body;
  EXPECT_TRUE(a.headers.contains("retry-after"));
  EXPECT_FALSE(server.exited()) << "the server stays up";
}

TEST_F(ServeTest, PagesHealthAndTheTaskListAnswer) {
  auto server = serve();
  const Answer health = support::get(server->url("/healthz"));
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(health.json()["ready"], true);
  const Answer index = support::get(server->url("/"));
  EXPECT_EQ(index.status, 200);
  EXPECT_NE(index.body.find("tasks/phong"), std::string::npos);
  EXPECT_NE(index.headers.at("content-security-policy").find("default-src 'none'"), std::string::npos);
  const Answer page = support::get(server->url("/tasks/phong"));
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("phong_frag.glsl"), std::string::npos);
  const Answer tasks = support::get(server->url("/api/tasks"));
  ASSERT_EQ(tasks.status, 200);
  EXPECT_EQ(tasks.json()[0]["name"], "phong");
  EXPECT_EQ(support::get(server->url("/tasks/nope")).status, 404);
  EXPECT_EQ(support::get(server->url("/elsewhere")).status, 404);
  EXPECT_EQ(server->stop(), 0) << "a server stopped by SIGTERM exits 0";
}

// Each request it cannot take: the status, a JSON error that says why; the server serves on.
TEST_F(ServeTest, RequestsItCannotTakeGetTheirStatusAndAReason) {
  auto server = serve({"--max-upload-kb", "640"});
  const std::string check = server->url("/api/check/phong");
  const auto error_of = [](const Answer& a) { return a.json().value("error", std::string()); };
  std::vector<Part> parts = reference_parts();

  Answer a = support::post(check, {parts[0]});
  EXPECT_EQ(a.status, 400);
  EXPECT_NE(error_of(a).find("'fragment' is missing"), std::string::npos) << a.body;

  a = support::post(check, {parts[0], parts[0], parts[1]});
  EXPECT_EQ(a.status, 400);
  EXPECT_NE(error_of(a).find("'vertex' came 2 times"), std::string::npos) << a.body;

  a = support::post(server->url("/api/check/nope"), parts);
  EXPECT_EQ(a.status, 404);
  EXPECT_NE(error_of(a).find("no task called 'nope'"), std::string::npos);

  // A name that is not UTF-8, or that holds markup: named back as valid, inert JSON.
  a = support::post(server->url("/api/check/%FF%3Cb%3E"), parts);
  EXPECT_EQ(a.status, 404);
  EXPECT_TRUE(a.json().is_object()) << a.body;
  EXPECT_NE(error_of(a).find("\xEF\xBF\xBD<b>"), std::string::npos) << a.body;

  a = support::get(check);
  EXPECT_EQ(a.status, 405);

  support::Request form(check);
  form.raw_body("vertex=1&fragment=2");
  a = form.perform();
  EXPECT_EQ(a.status, 415);
  EXPECT_NE(error_of(a).find("multipart/form-data"), std::string::npos);

  // Over the size limit, said in the message.
  std::vector<Part> big = parts;
  big[0].bytes = std::string(700 * 1024, 'x');
  a = support::post(check, big);
  EXPECT_EQ(a.status, 413);
  EXPECT_NE(error_of(a).find("640 KiB"), std::string::npos) << a.body;

  // The same without a length: read to its end and refused (chunked transfer).
  support::Request chunked(check, big, {"Transfer-Encoding: chunked"});
  a = chunked.perform();
  EXPECT_EQ(a.status, 413) << a.error;

  // Binary: a report that says which file is not text, and where.
  std::vector<Part> binary = parts;
  binary[1].bytes = std::string("\x7f" "ELF\x02\x01\x01\x00\x00\x00", 10) + std::string(500, '\0');
  binary[1].filename = "shader.bin";
  a = support::post(check, binary);
  ASSERT_EQ(a.status, 200);
  EXPECT_EQ(a.json()["verdict"], "compile_error");
  EXPECT_NE(a.body.find("shader.bin is not a text file"), std::string::npos) << a.body;

  // A hostile file name: its last part, made harmless, names the file in the report.
  std::vector<Part> named = parts;
  named[1].filename = "C:\\Users\\x\\<script>alert(1)</script>\"frag.glsl";
  a = support::post(check, named);
  ASSERT_EQ(a.status, 200);
  EXPECT_EQ(a.body.find("<script>"), std::string::npos) << "the name is JSON, escaped";
  EXPECT_EQ(a.json()["submission"].get<std::string>().find('"'), std::string::npos);

  // A header flood: the library refuses it (431 or 413) or closes; the server serves on.
  std::vector<std::string> flood;
  for (int i = 0; i < 200; ++i) flood.push_back("X-Flood-" + std::to_string(i) + ": " + std::string(1000, 'a'));
  a = support::post(check, parts, flood);
  EXPECT_TRUE(a.status == 431 || a.status == 413 || a.status == 0) << a.status;
  expect_still_serving(*server);
}

// A body that comes one byte a second holds its connection no longer than the upload's
// deadline, and holds nobody else up meanwhile.
TEST_F(ServeTest, ABodySentOneByteASecondIsCutOffAtItsDeadline) {
  auto server = serve({"--request-timeout", "2"});
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(server->port()));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  const std::string head =
      "POST /api/check/phong HTTP/1.1\r\nHost: x\r\nContent-Type: multipart/form-data; boundary=b\r\n"
      "Content-Length: 1000\r\n\r\n";
  ASSERT_EQ(::send(fd, head.data(), head.size(), MSG_NOSIGNAL), static_cast<ssize_t>(head.size()));
  const auto start = std::chrono::steady_clock::now();
  bool closed = false;
  for (int i = 0; i < 12 && !closed; ++i) {
    if (i == 1) expect_still_serving(*server);  // others are served meanwhile
    closed = ::send(fd, "-", 1, MSG_NOSIGNAL) != 1;
    char byte;
    if (!closed) {
      timeval wait{1, 0};
      setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof wait);
      const ssize_t n = ::recv(fd, &byte, 1, 0);
      closed = n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ::close(fd);
  EXPECT_TRUE(closed) << "still open after " << seconds << " s";
  EXPECT_LT(seconds, 8) << "cut off long after its 2 s deadline";
  expect_still_serving(*server);
}

TEST_F(ServeTest, AShaderThatLoopsGetsATimeoutReportAndTheNextCheckIsServed) {
  auto server = serve({"--timeout", "1", "--workers", "1"});
  const Answer a = support::post(server->url("/api/check/phong"), looping_parts());
  ASSERT_EQ(a.status, 200) << a.body;
  EXPECT_EQ(a.json()["verdict"], "timeout");
  EXPECT_NE(a.body.find("took longer than 1 s"), std::string::npos);
  expect_still_serving(*server);
}

TEST_F(ServeTest, AWorkerKilledInTheMiddleOfACheckGives500AndTheServerServesOn) {
  auto server = serve({"--timeout", "30", "--workers", "1"});
  const std::vector<pid_t> workers = server->workers();
  ASSERT_EQ(workers.size(), 1u);
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    ::kill(workers[0], SIGKILL);
  });
  const Answer a = support::post(server->url("/api/check/phong"), looping_parts());
  killer.join();
  EXPECT_EQ(a.status, 500) << a.body;
  EXPECT_NE(a.json().value("error", "").find("died while it checked these files"), std::string::npos) << a.body;
  // A fresh worker takes its place.
  for (int i = 0; i < 100 && support::get(server->url("/healthz")).status != 200; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  expect_still_serving(*server);
  EXPECT_NE(server->workers(), workers);
}

TEST_F(ServeTest, AClientOverItsRateGets429WithRetryAfter) {
  auto server = serve({"--rate", "6", "--burst", "2"});
  const std::string check = server->url("/api/check/phong");
  EXPECT_EQ(support::post(check, reference_parts()).status, 200);
  EXPECT_EQ(support::post(check, reference_parts()).status, 200);
  Answer a = support::post(check, reference_parts());
  EXPECT_EQ(a.status, 429);
  const int retry = std::stoi(a.headers.at("retry-after"));
  EXPECT_GE(retry, 1);
  EXPECT_LE(retry, 10);
  EXPECT_NE(a.json().value("error", "").find("wait"), std::string::npos);
}

TEST_F(ServeTest, AFullQueueGets503WithRetryAfter) {
  auto server = serve({"--workers", "1", "--queue", "1", "--timeout", "2", "--rate", "0"});
  // One check in the worker, one in the queue: the rest are refused while they wait.
  std::vector<Answer> answers(4);
  std::vector<std::thread> clients;
  for (std::size_t i = 0; i < answers.size(); ++i) {
    clients.emplace_back([&, i] { answers[i] = support::post(server->url("/api/check/phong"), looping_parts()); });
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
  }
  for (std::thread& t : clients) t.join();
  int refused = 0, timed_out = 0;
  for (const Answer& a : answers) {
    if (a.status == 503) {
      ++refused;
      EXPECT_GE(std::stoi(a.headers.at("retry-after")), 1);
    } else {
      EXPECT_EQ(a.status, 200) << a.body;
      EXPECT_EQ(a.json()["verdict"], "timeout");
      ++timed_out;
    }
  }
  EXPECT_GE(refused, 1);
  EXPECT_GE(timed_out, 1);
  expect_still_serving(*server);
}

TEST_F(ServeTest, TheCoursePasswordIsAskedForAndNothingElseOpensTheApi) {
  std::ofstream(dir_ / "token") << "  course-secret-42\n";
  auto server = serve({"--token-file", (dir_ / "token").string()});
  const std::string check = server->url("/api/check/phong");
  Answer a = support::post(check, reference_parts());
  EXPECT_EQ(a.status, 401);
  EXPECT_NE(a.headers["www-authenticate"].find("Bearer"), std::string::npos);
  EXPECT_EQ(support::post(check, reference_parts(), {"Authorization: Bearer course-secret-4"}).status, 401);
  EXPECT_EQ(support::post(check, reference_parts(), {"Authorization: Bearer course-secret-42x"}).status, 401);
  a = support::post(check, reference_parts(), {"Authorization: Bearer course-secret-42"});
  EXPECT_EQ(a.status, 200);
  EXPECT_EQ(a.json()["verdict"], "pass");
  // The page knows to ask for it.
  EXPECT_NE(support::get(server->url("/tasks/phong")).body.find("Course password"), std::string::npos);
}

// Nothing a student sends is written anywhere, unless --keep asks: then each check's files and
// report, in a folder of its own.
TEST_F(ServeTest, NothingIsWrittenUnlessKeepAsksAndThenEachCheckHasItsFolder) {
  fs::create_directories(dir_ / "home");
  fs::create_directories(dir_ / "tmp");
  {
    auto server = serve({"--no-cache"}, {"HOME=" + (dir_ / "home").string(), "TMPDIR=" + (dir_ / "tmp").string(),
                                         "XDG_CACHE_HOME=" + (dir_ / "home/.cache").string()});
    expect_still_serving(*server);
    server->stop();
  }
  for (const char* folder : {"home", "tmp"})
    for (const auto& e : fs::recursive_directory_iterator(dir_ / folder)) ADD_FAILURE() << "written: " << e.path();
  auto server = serve({"--keep", (dir_ / "kept").string()});
  expect_still_serving(*server);
  std::vector<fs::path> kept;
  for (const auto& e : fs::directory_iterator(dir_ / "kept")) kept.push_back(e.path());
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(support::file_text((kept[0] / "phong_frag.glsl").string()),
            support::file_text(kSource + "/reference/phong/phong_frag.glsl"));
  EXPECT_EQ(read_json(kept[0] / "report.json")["verdict"], "pass");
}

TEST_F(ServeTest, ItListensOnLoopbackUnlessToldOtherwise) {
  auto server = serve();
  std::ifstream tcp("/proc/net/tcp");
  const std::string listen = ":" + [&] {
    char hex[8];
    std::snprintf(hex, sizeof hex, "%04X", server->port());
    return std::string(hex);
  }();
  bool found = false;
  for (std::string line; std::getline(tcp, line);)
    if (line.find(listen + " 00000000:0000 0A") != std::string::npos) {
      found = true;
      EXPECT_NE(line.find("0100007F" + listen), std::string::npos) << "listens beyond loopback: " << line;
    }
  EXPECT_TRUE(found) << "no listening socket on port " << server->port();
}

}  // namespace
}  // namespace grader::testing
#else
#include <gtest/gtest.h>
TEST(ServeTest, NeedsLibcurl) {
  GTEST_SKIP() << "libcurl was not found: scripts/setup-deps --for-tests installs it (libcurl4-openssl-dev)";
}
#endif
