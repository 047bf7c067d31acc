#include "serve/server.h"

#include <arpa/inet.h>
#include <microhttpd.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <optional>

#include <nlohmann/json.hpp>

#include "grader/task.h"
#include "report/html.h"
#include "report/json.h"
#include "serve/rate.h"
#include "session/isolate.h"
#include "session/submission_files.h"
#include "session/unfinished.h"

namespace grader::serve {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// What one request is, kept by the library between the calls it makes for it.
struct Request {
  Clock::time_point began = Clock::now();
  bool check = false;          // POST /api/check/<name>; otherwise answered at once
  std::size_t task = 0;
  bool with_html = false;
  MHD_PostProcessor* post = nullptr;
  std::size_t received = 0;    // body bytes so far
  // The two fields: how often each came, its file name, its bytes.
  struct Field {
    int count = 0;
    std::string filename, text;
    std::uint64_t end = 0;  // the offset its last chunk ended at
  } fields[2];
  std::string last_key;
  // A refusal found while the body came, sent once it has (the library answers only then).
  int refused = 0;
  std::string refusal;
  bool submitted = false;
  bool queue_full = false;  // the pool had no room for it: refused once it is woken
  std::mutex mutex;  // guards `answer`, set on the pool's thread
  std::optional<CheckAnswer> answer;
  ~Request() {
    if (post) MHD_destroy_post_processor(post);
  }
};

}  // namespace

struct Server::State {
  std::vector<spec::Task> tasks;
  std::vector<TaskEntry> entries;
  std::vector<std::string> pages;  // each task's page
  std::string index;
  ServeOptions options;
  std::unique_ptr<CheckPool> pool;
  std::unique_ptr<RateLimiter> limiter;
  MHD_Daemon* daemon = nullptr;
  std::atomic<unsigned long> kept{0};

  MHD_Result handle(MHD_Connection* c, const std::string& url, const std::string& method, const char* data,
                    std::size_t* size, Request& r);
  MHD_Result begin_check(MHD_Connection* c, const std::string& name, Request& r);
  MHD_Result finish_check(MHD_Connection* c, Request& r);
  std::string client(MHD_Connection* c) const;
  void keep(const Request& r, const CheckAnswer& a, int status);
  json health() const;
};

namespace {

// Every answer's headers: nothing cached, nothing sniffed, no referrer.
MHD_Result respond(MHD_Connection* c, unsigned status, const std::string& body, const char* type,
                   const std::vector<std::pair<std::string, std::string>>& headers = {}) {
  MHD_Response* response =
      MHD_create_response_from_buffer(body.size(), const_cast<char*>(body.data()), MHD_RESPMEM_MUST_COPY);
  if (response == nullptr) return MHD_NO;
  MHD_add_response_header(response, "Content-Type", type);
  MHD_add_response_header(response, "Cache-Control", "no-store");
  MHD_add_response_header(response, "X-Content-Type-Options", "nosniff");
  MHD_add_response_header(response, "Referrer-Policy", "no-referrer");
  for (const auto& [name, value] : headers) MHD_add_response_header(response, name.c_str(), value.c_str());
  const MHD_Result queued = MHD_queue_response(c, status, response);
  MHD_destroy_response(response);
  return queued;
}

MHD_Result respond_json(MHD_Connection* c, unsigned status, const json& body,
                        const std::vector<std::pair<std::string, std::string>>& headers = {}) {
  return respond(c, status, report::dump_json(body), "application/json; charset=utf-8", headers);
}

MHD_Result refuse(MHD_Connection* c, unsigned status, const std::string& why,
                  const std::vector<std::pair<std::string, std::string>>& headers = {}) {
  return respond_json(c, status, json{{"error", why}}, headers);
}

MHD_Result respond_page(MHD_Connection* c, const std::string& html) {
  return respond(c, MHD_HTTP_OK, html, "text/html; charset=utf-8",
                 {{"Content-Security-Policy", kPagePolicy}, {"X-Frame-Options", "DENY"}});
}

std::string kib(std::size_t bytes) { return std::to_string((bytes + 1023) / 1024) + " KiB"; }

// The two fields' parts of a multipart body, as the library's post processor finds them.
MHD_Result take_field(void* cls, MHD_ValueKind, const char* key, const char* filename, const char*, const char*,
                      const char* data, uint64_t off, size_t size) {
  Request& r = *static_cast<Request*>(cls);
  const std::string name = key ? key : "";
  const int which = name == "vertex" ? 0 : name == "fragment" ? 1 : -1;
  if (which < 0) return MHD_YES;  // another field: not ours, ignored (its bytes still count)
  Request::Field& f = r.fields[which];
  // A part that starts again at offset 0 is the field a second time.
  if (off == 0 && (r.last_key != name || f.end != 0 || f.count == 0)) {
    ++f.count;
    f.text.clear();
    f.filename = filename ? filename : "";
  }
  r.last_key = name;
  f.text.append(data, size);
  f.end = off + size;
  return MHD_YES;
}

bool starts_with_ci(const std::string& text, const std::string& prefix) {
  if (text.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(text[i])) != prefix[i]) return false;
  return true;
}

// Two strings compared in time that does not depend on where they differ.
bool same_secret(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i % (b.size() + 1)]);
  return diff == 0;
}

}  // namespace

std::string Server::State::client(MHD_Connection* c) const {
  if (options.forwarded)
    if (const char* forwarded = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "X-Forwarded-For")) {
      std::string list = forwarded;
      const std::size_t comma = list.rfind(',');
      std::string last = comma == std::string::npos ? list : list.substr(comma + 1);
      const auto first = last.find_first_not_of(" \t"), end = last.find_last_not_of(" \t");
      if (first != std::string::npos) return last.substr(first, end - first + 1);
    }
  const MHD_ConnectionInfo* info = MHD_get_connection_info(c, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
  if (info == nullptr || info->client_addr == nullptr) return "?";
  char text[INET6_ADDRSTRLEN] = {0};
  const sockaddr* a = info->client_addr;
  if (a->sa_family == AF_INET)
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a)->sin_addr, text, sizeof text);
  else if (a->sa_family == AF_INET6)
    inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6*>(a)->sin6_addr, text, sizeof text);
  return text;
}

json Server::State::health() const {
  const PoolStatus s = pool->status();
  json j = {{"ready", s.ready > 0}, {"workers", s.workers}, {"workers_ready", s.ready},
            {"busy", s.busy},      {"queued", s.queued}};
  if (!s.trouble.empty()) j["trouble"] = s.trouble;
  return j;
}

// The first call for a check: everything that can be refused before the body is read.
MHD_Result Server::State::begin_check(MHD_Connection* c, const std::string& name, Request& r) {
  if (!options.token.empty()) {
    const char* given = MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_AUTHORIZATION);
    const std::string text = given ? given : "";
    if (!starts_with_ci(text, "bearer ") || !same_secret(text.substr(7), options.token))
      return refuse(c, MHD_HTTP_UNAUTHORIZED,
                    given ? "That course password is not the right one." : "This server asks for the course password.",
                    {{"WWW-Authenticate", "Bearer realm=\"grader\""}});
  }
  std::size_t task = tasks.size();
  for (std::size_t t = 0; t < tasks.size(); ++t)
    if (tasks[t].name == name) task = t;
  if (task == tasks.size()) return refuse(c, MHD_HTTP_NOT_FOUND, "This server has no task called '" + name + "'.");
  if (auto wait = limiter->take(client(c)))
    return refuse(c, MHD_HTTP_TOO_MANY_REQUESTS,
                  "You have sent many checks in a short time: wait " + std::to_string(*wait) + " s and send again.",
                  {{"Retry-After", std::to_string(*wait)}});
  const PoolStatus s = pool->status();
  if (s.ready == 0 && !s.trouble.empty())
    return refuse(c, MHD_HTTP_SERVICE_UNAVAILABLE, "The server cannot check shaders at the moment: " + s.trouble,
                  {{"Retry-After", "30"}});
  const char* type = MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_TYPE);
  if (type == nullptr || !starts_with_ci(type, "multipart/form-data"))
    return refuse(c, MHD_HTTP_UNSUPPORTED_MEDIA_TYPE,
                  "Send the two files as multipart/form-data, in the fields 'vertex' and 'fragment'.");
  if (const char* length = MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH)) {
    char* end = nullptr;
    const unsigned long long bytes = std::strtoull(length, &end, 10);
    if (end != length && bytes > options.max_request_bytes)
      return refuse(c, MHD_HTTP_CONTENT_TOO_LARGE,
                    "This request is " + kib(bytes) + "; the server takes at most " + kib(options.max_request_bytes) +
                        " (each shader file at most " + kib(runner::kMaxShaderBytes) + ").");
  }
  r.post = MHD_create_post_processor(c, 65536, &take_field, &r);
  if (r.post == nullptr)
    return refuse(c, MHD_HTTP_BAD_REQUEST, "The body could not be read as multipart/form-data (no boundary?).");
  r.check = true;
  r.task = task;
  const char* with = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "with");
  r.with_html = with != nullptr && std::string(with) == "html";
  return MHD_YES;
}

void Server::State::keep(const Request& r, const CheckAnswer& a, int status) {
  if (options.keep_dir.empty()) return;
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::gmtime(&now));
  const fs::path folder =
      fs::path(options.keep_dir) / (std::string(stamp) + "-" + std::to_string(::getpid()) + "-" + std::to_string(++kept));
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return;
  const spec::Task& task = tasks[r.task];
  const std::string names[2] = {task.vertex_file, task.fragment_file};
  for (int i = 0; i < 2; ++i) (void)report::write_file_atomically((folder / names[i]).string(), r.fields[i].text);
  (void)report::write_file_atomically((folder / "report.json").string(),
                              a.kind == CheckAnswer::Kind::report ? a.report_json
                                                                  : report::dump_json(json{{"status", status}, {"error", a.why}}));
}

// The last call for a check, once the whole body is there: the fields, then the pool.
MHD_Result Server::State::finish_check(MHD_Connection* c, Request& r) {
  if (r.refused != 0) return refuse(c, static_cast<unsigned>(r.refused), r.refusal);
  if (!r.submitted) {
    for (int i = 0; i < 2; ++i) {
      const char* field = i == 0 ? "vertex" : "fragment";
      if (r.fields[i].count == 0)
        return refuse(c, MHD_HTTP_BAD_REQUEST,
                      std::string("The field '") + field + "' is missing: send the " + field + " shader in it.");
      if (r.fields[i].count > 1)
        return refuse(c, MHD_HTTP_BAD_REQUEST,
                      std::string("The field '") + field + "' came " + std::to_string(r.fields[i].count) +
                          " times: send each shader once.");
    }
    CheckRequest request;
    request.task = r.task;
    request.page = r.with_html;
    for (int i = 0; i < 2; ++i) request.files[static_cast<std::size_t>(i)] = {r.fields[i].filename, r.fields[i].text};
    // Suspended before the pool can answer, so that its answer always finds the request waiting.
    MHD_suspend_connection(c);
    r.submitted = true;
    const bool queued = pool->submit(std::move(request), [&r, c](CheckAnswer answer) {
      {
        std::lock_guard lock(r.mutex);
        r.answer = std::move(answer);
      }
      MHD_resume_connection(c);
    });
    if (!queued) {
      r.queue_full = true;  // said once the library calls again (it cannot be said while suspended)
      MHD_resume_connection(c);
    }
    return MHD_YES;
  }
  if (r.queue_full) {
    const PoolStatus s = pool->status();
    const double seconds =
        std::max(1.0, s.mean_check_seconds) * static_cast<double>(s.queued + 1) / std::max(1, s.workers);
    const std::string wait = std::to_string(static_cast<int>(std::ceil(seconds)));
    return refuse(c, MHD_HTTP_SERVICE_UNAVAILABLE,
                  "The server is checking many submissions right now: send yours again in " + wait + " s.",
                  {{"Retry-After", wait}});
  }
  std::optional<CheckAnswer> answer;
  {
    std::lock_guard lock(r.mutex);
    answer = std::move(r.answer);
    r.answer.reset();
  }
  if (!answer) {  // woken without an answer: wait on
    MHD_suspend_connection(c);
    return MHD_YES;
  }
  const spec::Task& task = tasks[r.task];
  const auto report_answer = [&](const std::string& report_json, const std::string& html) {
    keep(r, *answer, 200);
    if (!r.with_html) return respond(c, MHD_HTTP_OK, report_json, "application/json; charset=utf-8");
    // The page's answer: both in one object (the report's JSON inserted as it is).
    return respond(c, MHD_HTTP_OK,
                   "{\"report\": " + report_json + ", \"html\": " +
                       json(html).dump(-1, ' ', false, json::error_handler_t::replace) + "}",
                   "application/json; charset=utf-8");
  };
  const auto unfinished = [&](runner::Unfinished why, const std::string& what) {
    Report report = runner::unfinished_report(task, "uploaded files", why, pool->time_limit(), what);
    return report_answer(report::dump_json(report::to_json(report)), report::submission_html(report));
  };
  using Kind = CheckAnswer::Kind;
  switch (answer->kind) {
    case Kind::report:
      return report_answer(answer->report_json, answer->html);
    case Kind::timed_out:
      return unfinished(runner::Unfinished::timed_out, "");
    case Kind::out_of_memory:
      return unfinished(runner::Unfinished::out_of_memory, answer->why);
    case Kind::crashed:
      keep(r, *answer, 500);
      return refuse(c, MHD_HTTP_INTERNAL_SERVER_ERROR,
                    "The grading process died while it checked these files (" + answer->why +
                        "): the shader compiler or the GL driver crashed on them. The server is still up: send "
                        "them again, and if it happens again, simplify the code you changed last or show it to "
                        "the teaching staff.");
    case Kind::failed:
      keep(r, *answer, 500);
      return refuse(c, MHD_HTTP_INTERNAL_SERVER_ERROR,
                    "The server could not check shaders for this task: " + answer->why +
                        " (this is the server's problem, not your shaders': tell the teaching staff).");
    case Kind::stopped:
      return refuse(c, MHD_HTTP_SERVICE_UNAVAILABLE, "The server could not check these files: " + answer->why + ".",
                    {{"Retry-After", "10"}});
  }
  return MHD_NO;
}

MHD_Result Server::State::handle(MHD_Connection* c, const std::string& url, const std::string& method,
                                 const char* data, std::size_t* size, Request& r) {
  if (r.check) {
    if (*size > 0) {
      // The body, as it comes: a deadline for the whole of it, and a size limit.
      r.received += *size;
      // A body too slow to wait for is cut off at its deadline: the connection is closed (the
      // library answers only once the whole body is in, and this one's would hold a connection).
      if (std::chrono::duration<double>(Clock::now() - r.began).count() > options.request_seconds) return MHD_NO;
      if (r.refused == 0 && r.received > options.max_request_bytes) {
        r.refused = MHD_HTTP_CONTENT_TOO_LARGE;
        r.refusal = "This request is over the server's limit of " + kib(options.max_request_bytes) +
                    " (each shader file at most " + kib(runner::kMaxShaderBytes) + ").";
      }
      if (r.refused == 0 && MHD_post_process(r.post, data, *size) != MHD_YES) {
        r.refused = MHD_HTTP_BAD_REQUEST;
        r.refusal = "The body could not be read as multipart/form-data.";
      }
      *size = 0;
      // A body too large is read to its end and dropped, then refused with 413, unless it goes on
      // far past the limit (then cut off too).
      if (r.refused != 0 && r.received > 8 * options.max_request_bytes) return MHD_NO;
      return MHD_YES;
    }
    return finish_check(c, r);
  }
  // Everything else is answered at the first call.
  const bool get = method == MHD_HTTP_METHOD_GET || method == MHD_HTTP_METHOD_HEAD;
  if (url.starts_with("/api/check/")) {
    if (method != MHD_HTTP_METHOD_POST)
      return refuse(c, MHD_HTTP_METHOD_NOT_ALLOWED, "Send the files with POST.", {{"Allow", "POST"}});
    return begin_check(c, url.substr(std::strlen("/api/check/")), r);
  }
  if (!get) return refuse(c, MHD_HTTP_METHOD_NOT_ALLOWED, "Only GET is answered here.", {{"Allow", "GET, HEAD"}});
  if (url == "/") return respond_page(c, index);
  if (url == "/healthz") {
    const json h = health();
    return respond_json(c, h["ready"].get<bool>() ? MHD_HTTP_OK : MHD_HTTP_SERVICE_UNAVAILABLE, h);
  }
  if (url == "/api/tasks") {
    json list = json::array();
    for (const TaskEntry& e : entries)
      list.push_back({{"name", e.name}, {"title", e.title}, {"vertex", e.vertex_names}, {"fragment", e.fragment_names}});
    return respond_json(c, MHD_HTTP_OK, list);
  }
  if (url.starts_with("/tasks/")) {
    const std::string name = url.substr(std::strlen("/tasks/"));
    for (std::size_t t = 0; t < entries.size(); ++t)
      if (entries[t].name == name) return respond_page(c, pages[t]);
    return refuse(c, MHD_HTTP_NOT_FOUND, "This server has no task called '" + name + "'.");
  }
  return refuse(c, MHD_HTTP_NOT_FOUND, "Nothing is here: the tasks are listed at /.");
}

namespace {

MHD_Result on_request(void* cls, MHD_Connection* c, const char* url, const char* method, const char*,
                      const char* data, size_t* size, void** context) {
  if (*context == nullptr) *context = new Request;
  // Nothing a request does may take the server down: what throws (memory, say) is a 500.
  try {
    return static_cast<Server::State*>(cls)->handle(c, url ? url : "", method, data, size,
                                                    *static_cast<Request*>(*context));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grader serve: internal error: %s\n", e.what());
    return refuse(c, MHD_HTTP_INTERNAL_SERVER_ERROR, "The server could not answer this request (an internal error).");
  }
}

void on_completed(void*, MHD_Connection*, void** context, MHD_RequestTerminationCode) {
  delete static_cast<Request*>(*context);
  *context = nullptr;
}

// The library's own complaints (a malformed request it refused, a socket error), to standard
// error, one line each.
void on_log(void*, const char* format, va_list ap) {
  char line[1024];
  std::vsnprintf(line, sizeof line, format, ap);
  std::string text = line;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::fprintf(stderr, "grader serve: %s\n", text.c_str());
}

}  // namespace

Server::Server(std::unique_ptr<State> state) : state_(std::move(state)) {}

Result<std::unique_ptr<Server>> Server::start(std::vector<spec::Task> tasks, const ServeOptions& options,
                                              std::unique_ptr<CheckPool> pool) {
  auto state = std::make_unique<State>();
  state->options = options;
  state->pool = std::move(pool);
  state->limiter = std::make_unique<RateLimiter>(options.rate_per_minute, options.burst);
  for (const spec::Task& t : tasks) {
    state->entries.push_back(TaskEntry{t.name, t.title, t.vertex_names, t.fragment_names});
    state->pages.push_back(task_page(state->entries.back(), !options.token.empty(), options.max_request_bytes,
                                     runner::kMaxShaderBytes));
  }
  state->index = index_page(state->entries);
  state->tasks = std::move(tasks);
  // The address to listen on, as getaddrinfo reads it ("127.0.0.1", "::1", "0.0.0.0", a name).
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(options.port);
  if (int rc = getaddrinfo(options.host.c_str(), port.c_str(), &hints, &found); rc != 0)
    return fail("cannot listen on '" + options.host + "': " + gai_strerror(rc));
  sockaddr_storage address{};
  std::memcpy(&address, found->ai_addr, found->ai_addrlen);
  const bool six = found->ai_family == AF_INET6;
  freeaddrinfo(found);
  unsigned flags = MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_EPOLL | MHD_ALLOW_SUSPEND_RESUME | MHD_USE_ERROR_LOG;
  if (six) flags |= MHD_USE_IPv6;
  State* s = state.get();
  s->daemon = MHD_start_daemon(
      flags, static_cast<uint16_t>(options.port), nullptr, nullptr, &on_request, s,
      MHD_OPTION_EXTERNAL_LOGGER, &on_log, nullptr,
      MHD_OPTION_SOCK_ADDR, reinterpret_cast<sockaddr*>(&address),
      MHD_OPTION_CONNECTION_LIMIT, static_cast<unsigned>(options.connections),
      MHD_OPTION_PER_IP_CONNECTION_LIMIT, static_cast<unsigned>(options.connections_per_client),
      MHD_OPTION_CONNECTION_TIMEOUT, static_cast<unsigned>(std::max(1.0, options.idle_seconds)),
      MHD_OPTION_CONNECTION_MEMORY_LIMIT, static_cast<size_t>(64 * 1024),
      MHD_OPTION_NOTIFY_COMPLETED, &on_completed, nullptr,
      MHD_OPTION_END);
  if (s->daemon == nullptr)
    return fail("cannot listen on " + options.host + " port " + port + ": " + std::strerror(errno) +
                " (another server on that port? give another with --port)");
  return std::unique_ptr<Server>(new Server(std::move(state)));
}

Server::~Server() {
  // No new connections; the pool answers every check it holds (which resumes each waiting
  // request: the library must have none suspended when it stops), then the library stops.
  MHD_quiesce_daemon(state_->daemon);
  state_->pool->stop();
  MHD_stop_daemon(state_->daemon);
}

int Server::port() const {
  const MHD_DaemonInfo* info = MHD_get_daemon_info(state_->daemon, MHD_DAEMON_INFO_BIND_PORT);
  return info ? info->port : 0;
}

const CheckPool& Server::pool() const { return *state_->pool; }

}  // namespace grader::serve
