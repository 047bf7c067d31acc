#include "serve/worker.h"

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <iostream>
#include <list>
#include <memory>

#include <nlohmann/json.hpp>

#include "classroom/image_writer.h"
#include "report/html.h"
#include "report/json.h"
#include "serve/protocol.h"
#include "serve/sandbox.h"
#include "session/isolate.h"
#include "session/session.h"

namespace grader::serve {
namespace {

using nlohmann::json;

Result<WorkerOptions> options_of(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail(std::string("the worker's options are not JSON"));
  WorkerOptions o;
  try {
    o.tasks = j.at("tasks").get<std::vector<std::string>>();
    auto backend = engine::parse_backend(j.at("backend").get<std::string>());
    if (!backend) return std::unexpected(backend.error());
    o.check.backend = *backend;
    o.check.resolution = j.at("resolution").get<int>();
    o.check.cache_dir = j.at("cache_dir").get<std::string>();
    o.check.parallel_judging = j.at("parallel_judging").get<bool>();
    o.memory_bytes = j.at("memory_bytes").get<std::size_t>();
    o.open_at_start = j.at("open_at_start").get<std::size_t>();
    o.sandbox = j.at("sandbox").get<bool>();
    o.image_writer = j.at("image_writer").get<std::string>();
  } catch (const json::exception& e) {
    return fail(std::string("the worker's options: ") + e.what());
  }
  o.check.images = CheckOptions::Images::shown;
  return o;
}

// The worker's open sessions, the most recently used first.
class Sessions {
 public:
  explicit Sessions(const WorkerOptions& options) : options_(options) {}

  Result<runner::Session*> get(std::size_t task) {
    for (auto it = open_.begin(); it != open_.end(); ++it)
      if (it->first == task) {
        open_.splice(open_.begin(), open_, it);
        return open_.front().second.get();
      }
    if (task >= options_.tasks.size()) return fail("no task number " + std::to_string(task));
    auto spec = load_task(options_.tasks[task]);
    if (!spec) return std::unexpected(spec.error());
    // The least used goes first, so that no more than kSessionsPerWorker are open at any time
    // (the worker's memory limit counts them all).
    if (open_.size() >= kSessionsPerWorker) open_.pop_back();
    auto session = runner::Session::open(*spec, options_.check);
    if (!session) return std::unexpected(session.error());
    open_.emplace_front(task, std::move(*session));
    return open_.front().second.get();
  }

 private:
  const WorkerOptions& options_;
  std::list<std::pair<std::size_t, std::unique_ptr<runner::Session>>> open_;
};

// One check: the frame's files graded in memory; the report as JSON and its page.
Frame answer(Sessions& sessions, const Frame& request) {
  if (request.type != 'C' || request.fields.size() != 6 || request.fields[0].size() > 9)
    return Frame{'E', {"the server sent a request the worker cannot read"}};
  std::size_t task = 0;
  try {
    task = std::stoul(request.fields[0]);
  } catch (const std::exception&) {
    return Frame{'E', {"the server sent a request the worker cannot read"}};
  }
  auto session = sessions.get(task);
  if (!session) return Frame{'E', {format_problem(session.error())}};
  Submission submission;
  submission.files = std::array<InMemoryFile, 2>{InMemoryFile{request.fields[1], request.fields[2]},
                                                 InMemoryFile{request.fields[3], request.fields[4]}};
  // The report and, when asked for, its page with the pictures inlined: all in memory (nothing
  // written to disk). Without the page no picture is made.
  if (request.fields[5] != "page") return Frame{'A', {report::dump_json(report::to_json((*session)->check(submission, ""))), ""}};
  const runner::Session::Page page = (*session)->check_page(submission);
  return Frame{'A', {report::dump_json(report::to_json(page.report)), page.html}};
}

}  // namespace

std::string options_frame(const WorkerOptions& o) {
  const json j = {{"tasks", o.tasks},
                  {"backend", engine::backend_name(o.check.backend)},
                  {"resolution", o.check.resolution},
                  {"cache_dir", o.check.cache_dir},
                  {"parallel_judging", o.check.parallel_judging},
                  {"memory_bytes", o.memory_bytes},
                  {"open_at_start", o.open_at_start},
                  {"sandbox", o.sandbox},
                  {"image_writer", o.image_writer}};
  return encode_frame(Frame{'O', {j.dump()}});
}

int worker_main() {
  signal(SIGINT, SIG_IGN);  // the server decides when its workers stop
  signal(SIGPIPE, SIG_IGN);
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // and a server killed with -9 takes them along
  FrameReader reader;
  const auto refuse = [](const std::string& why) {
    write_frame(kAnswerFd, Frame{'F', {why}});
    return 2;
  };
  const std::optional<Frame> first = read_frame(kRequestFd, reader);
  if (!first || first->type != 'O' || first->fields.size() != 1)
    return refuse("the worker was started without its options");
  auto options = options_of(first->fields[0]);
  if (!options) return refuse(format_problem(options.error()));
  runner::limit_memory(options->memory_bytes);
  // Its pictures are encoded by the one image writer (its OpenImageIO module loaded once for
  // every worker); without one, here.
  if (!options->image_writer.empty() && !runner::ImageWriter::use(options->image_writer))
    std::cerr << "grader serve: worker " << ::getpid() << " cannot reach the image writer: it encodes its own pictures\n";
  Sessions sessions(*options);
  for (std::size_t t = 0; t < std::min(options->open_at_start, options->tasks.size()); ++t)
    if (auto opened = sessions.get(t); !opened)
      return refuse(runner::with_memory_hint(format_problem(opened.error()), options->memory_bytes));
  if (options->sandbox)
    if (auto sandboxed = enter_sandbox(); !sandboxed)
      std::cerr << "grader serve: worker " << ::getpid() << " runs without a syscall filter: "
                << format_problem(sandboxed.error()) << "\n";
  if (!write_frame(kAnswerFd, Frame{'R', {}})) return 0;
  while (const std::optional<Frame> request = read_frame(kRequestFd, reader))
    if (!write_frame(kAnswerFd, answer(sessions, *request))) break;
  return 0;
}

}  // namespace grader::serve
