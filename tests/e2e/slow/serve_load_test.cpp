// `grader serve` under a bounded load: 300 checks from 16 clients at once, each a sample of
// phong, with a queue of 8 so that some are refused. Every answer is a valid report with the
// verdict `check` gives that sample, or a clear refusal (503 or 429, with Retry-After; the
// client sends that check again a moment later); the server's memory stays flat from the first
// hundred reports to the last.
#ifdef GRADER_HAVE_CURL
#include <gtest/gtest.h>

#include "checks/samples.h"
#include "support/serve_client.h"
#include "support/temp_folder.h"

namespace grader::testing {
namespace {

class ServeLoadTest : public support::TempFolderTest {};

TEST_F(ServeLoadTest, ThreeHundredChecksFromSixteenClientsEachGetAReportOrAClearRefusal) {
  support::ServeProcess server({"phong", "--workers", "2", "--queue", "8", "--rate", "0"},
                               (dir_ / "serve.log").string());
  ASSERT_TRUE(server.wait_ready()) << server.log();
  auto samples = runner::find_samples(std::string(GRADER_SOURCE_DIR) + "/submissions");
  ASSERT_TRUE(samples);
  std::erase_if(*samples, [](const runner::Sample& s) { return s.task != "phong"; });
  ASSERT_FALSE(samples->empty());

  constexpr int kRequests = 300, kClients = 16;
  CURLM* multi = curl_multi_init();
  struct Running {
    std::unique_ptr<support::Request> request;
    const runner::Sample* sample;
  };
  std::map<CURL*, Running> running;
  std::vector<std::pair<std::chrono::steady_clock::time_point, const runner::Sample*>> again;
  int started = 0, reports = 0, refused = 0;
  long rss_after_100 = 0, workers_after_100 = 0;
  const auto workers_rss = [&] {
    long total = 0;
    for (pid_t w : server.workers()) total += support::ServeProcess::status_field(w, "VmRSS:");
    return total;
  };
  const auto send = [&](const runner::Sample& s) {
    auto request = std::make_unique<support::Request>(
        server.url("/api/check/phong"), support::shader_parts(s.folder, "phong_vert.glsl", "phong_frag.glsl"),
        std::vector<std::string>{}, 120);
    CURL* handle = request->handle();
    curl_multi_add_handle(multi, handle);
    running[handle] = {std::move(request), &s};
  };
  for (; started < kClients; ++started) send((*samples)[static_cast<std::size_t>(started) % samples->size()]);
  while (reports < kRequests) {
    int active = 0;
    curl_multi_perform(multi, &active);
    curl_multi_poll(multi, nullptr, 0, 20, nullptr);
    // Refused checks go again a moment later (a real client waits for Retry-After).
    const auto now = std::chrono::steady_clock::now();
    for (auto it = again.begin(); it != again.end();)
      if (it->first <= now) {
        send(*it->second);
        it = again.erase(it);
      } else {
        ++it;
      }
    int left = 0;
    while (CURLMsg* message = curl_multi_info_read(multi, &left)) {
      if (message->msg != CURLMSG_DONE) continue;
      auto it = running.find(message->easy_handle);
      ASSERT_NE(it, running.end());
      const support::Answer a = it->second.request->finish(message->data.result);
      const runner::Sample& s = *it->second.sample;
      curl_multi_remove_handle(multi, message->easy_handle);
      running.erase(it);
      if (a.status == 200) {
        const nlohmann::json report = a.json();
        ASSERT_TRUE(report.is_object()) << s.name << ": " << a.body;
        EXPECT_EQ(report["verdict"], verdict_name(s.verdict)) << s.name;
        if (++reports == 100) {
          rss_after_100 = server.rss_kib();
          workers_after_100 = workers_rss();
        }
        if (started < kRequests) send((*samples)[static_cast<std::size_t>(started++) % samples->size()]);
      } else {
        ASSERT_TRUE(a.status == 503 || a.status == 429) << s.name << ": " << a.status << " " << a.error << a.body;
        EXPECT_TRUE(a.headers.contains("retry-after")) << a.status;
        EXPECT_TRUE(a.json().contains("error")) << a.body;
        ++refused;
        again.emplace_back(std::chrono::steady_clock::now() + std::chrono::milliseconds(200), &s);
      }
    }
  }
  curl_multi_cleanup(multi);
  const long rss_after_300 = server.rss_kib(), workers_after_300 = workers_rss();
  EXPECT_GE(refused, 1) << "16 clients and a queue of 8: some checks wait for room";
  // Flat: what the server holds does not grow with the checks it has answered.
  EXPECT_LT(rss_after_300 - rss_after_100, 8 * 1024) << rss_after_100 << " KiB after 100, " << rss_after_300
                                                      << " KiB after 300";
  EXPECT_LT(workers_after_300 - workers_after_100, 32 * 1024)
      << "the workers: " << workers_after_100 << " KiB after 100, " << workers_after_300 << " KiB after 300";
  std::cout << "  workers' RSS " << workers_after_100 << " -> " << workers_after_300 << " KiB\n";
  std::cout << "  " << reports << " reports, " << refused << " refused; server RSS " << rss_after_100 << " -> "
            << rss_after_300 << " KiB\n";
  const nlohmann::json health = support::get(server.url("/healthz")).json();
  EXPECT_EQ(health["ready"], true);
  EXPECT_EQ(health["queued"], 0);
}

}  // namespace
}  // namespace grader::testing
#endif
