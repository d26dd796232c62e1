// The learner's dashboard while a learner and two actors train (real processes, DDS on
// loopback, the dashboard on a free port with an access token): /api/status shows both actors
// live and a rising update count; /metrics passes `promtool check metrics`; headless Chromium
// renders the page with live values (charts fed, the actor table filled) and saves a
// screenshot; requests for data without the token get 401 (one in the URL does not count), the
// page's sign-in sets an HttpOnly cookie, a large body gets 413 and a bad parameter 400; the
// token is in no file of the run directory.
#include <filesystem>
#include <fstream>
#include <regex>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <httplib.h>

#include "common/metrics/mask_log.h"
#include "tests/support/processes.h"

namespace cfsnav::testing {
namespace {

// The update count in an /api/status body (its "status" is the latest metrics line), read with
// protobuf's strict JSON parser, so the body must be valid JSON; -1 when it is not or has none.
double StatusUpdate(const std::string& body) {
  google::protobuf::Struct parsed;
  if (!google::protobuf::util::JsonStringToMessage(body, &parsed).ok()) return -1;
  const auto& fields = parsed.fields();
  if (!fields.contains("status") || !fields.at("status").has_struct_value()) return -1;
  const auto& line = fields.at("status").struct_value().fields();
  return line.contains("update") ? line.at("update").number_value() : -1;
}

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr const char* kToken = "s3cret-token";

bool Have(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

// Runs `command` with its output in `out`; its exit code.
int Shell(const std::string& command, const fs::path& out) {
  const int rc = std::system((command + " > '" + out.string() + "' 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(DashboardTest, LiveStatusMetricsAndThePageInChromium) {
  const fs::path dir = FreshTempDir("cfsnav_dashboard_");
  const fs::path config = dir / "cluster.pbtxt", run = dir / "run", log = dir / "launch.log";
  std::ofstream(config) << "env { num_uavs: 3 max_episode_steps: 40 }\n"
                           "camera { width: 32 height: 32 frame_stack: 2 }\n"
                           "network { hidden_dim: 32 num_filters: 8 cfs { mlp_hidden: 8 } }\n"
                           "sac { batch_size: 32 }\n"
                           "replay { capacity: 20000 min_size_to_sample: 200 samples_per_insert: 4 }\n"
                           "actor { steps_per_batch: 5 random_steps: 50 status_period_s: 0.5 }\n"
                           "learner { broadcast_every_updates: 10 metrics_every_updates: 10 mask_every_updates: 20 }\n"
                           "dashboard { port: 0 access_token: \""
                        << kToken << "\" }\n"
                        << "transport { domain_id: " << TestDomainId(37) << " }\n";
  ScopedChild launcher(Spawn("cfsnav-launch", {"--config", config, "--run-dir", run, "--actors", "2"}, log));
  ASSERT_GT(launcher.pid(), 0);
  std::smatch m;
  int port = 0;
  ASSERT_TRUE(WaitFor(
      [&] {
        const std::string text = ReadFile(log);
        if (!std::regex_search(text, m, std::regex(R"(dashboard at http://127\.0\.0\.1:(\d+)/)"))) return false;
        port = std::stoi(m[1]);
        return true;
      },
      60s))
      << ReadFile(log);
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(10, 0);
  const httplib::Headers auth = {{"Authorization", std::string("Bearer ") + kToken}};

  // Without the token: 401 for every piece of data, the token in the URL not looked at; the
  // page itself (no data) is served. A bad parameter: 400.
  for (const std::string& path : std::vector<std::string>{"/metrics", "/api/status", "/api/history?since=0",
                                                          "/api/masks", std::string("/api/status?token=") + kToken}) {
    auto res = client.Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 401) << path;
  }
  auto page_without_token = client.Get("/");
  ASSERT_TRUE(page_without_token);
  EXPECT_EQ(page_without_token->status, 200);
  auto bad = client.Get("/api/history?since=abc", auth);
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  // The page's sign-in: a wrong token, or the right one in the URL, gets 401 and no cookie; the
  // right one as the body an HttpOnly, SameSite cookie, which then opens the data.
  for (const auto& [path, body] : std::vector<std::pair<std::string, std::string>>{
           {"/login", "not-it"}, {std::string("/login?token=") + kToken, ""}}) {
    auto wrong = client.Post(path, body, "text/plain");
    ASSERT_TRUE(wrong) << path;
    EXPECT_EQ(wrong->status, 401) << path;
    EXPECT_FALSE(wrong->has_header("Set-Cookie")) << path;
  }
  auto signed_in = client.Post("/login", kToken, "text/plain");
  ASSERT_TRUE(signed_in);
  EXPECT_EQ(signed_in->status, 204);
  const std::string cookie = signed_in->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos) << cookie;
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos) << cookie;
  auto with_cookie = client.Get("/api/status", {{"Cookie", cookie.substr(0, cookie.find(';'))}});
  ASSERT_TRUE(with_cookie);
  EXPECT_EQ(with_cookie->status, 200);
  // A body over the server's limit is refused before it is read.
  auto huge = client.Post("/login", std::string(1 << 20, 'x'), "text/plain");
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->status, 413);

  // Both actors live, updates rising.
  const auto status = [&] {
    auto res = client.Get("/api/status", auth);
    return res && res->status == 200 ? res->body : std::string();
  };
  const auto live_actors = [](const std::string& body) {
    int n = 0;
    for (std::size_t at = 0; (at = body.find("\"state\":\"live\"", at)) != std::string::npos; ++at) ++n;
    return n;
  };
  std::string first;
  ASSERT_TRUE(WaitFor(
      [&] {
        first = status();
        return live_actors(first) == 2 && StatusUpdate(first) >= 50;
      },
      120s))
      << first << "\n"
      << ReadFile(log);
  std::string later;
  ASSERT_TRUE(WaitFor(
      [&] {
        later = status();
        return StatusUpdate(later) > StatusUpdate(first) + 20;
      },
      60s))
      << later;
  EXPECT_NE(later.find("\"host\":"), std::string::npos);
  // The history the charts read is valid JSON, one metrics line per element.
  auto history = client.Get("/api/history?since=0", auth);
  ASSERT_TRUE(history);
  google::protobuf::ListValue lines;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(history->body, &lines).ok()) << history->body.substr(0, 500);
  EXPECT_GT(lines.values_size(), 0);
  // The CFS masks' lines, each with every channel of the latent mask.
  auto masks = client.Get("/api/masks?since=-1", auth);
  ASSERT_TRUE(masks);
  google::protobuf::ListValue mask_lines;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(masks->body, &mask_lines).ok()) << masks->body.substr(0, 500);
  ASSERT_GT(mask_lines.values_size(), 0) << masks->body.substr(0, 500);
  const auto& mask_line = mask_lines.values(0).struct_value().fields();
  EXPECT_EQ(static_cast<int64_t>(mask_line.at("update").number_value()) % 20, 0);
  EXPECT_TRUE(mask_line.contains("latent.0")) << masks->body.substr(0, 500);
  // The same lines in the run directory's mask log.
  std::ifstream mask_log(metrics::MaskLogPath(run.string()));
  std::string first_mask_line;
  ASSERT_TRUE(std::getline(mask_log, first_mask_line)) << metrics::MaskLogPath(run.string());
  const auto mask_record = metrics::MetricsRecord::Parse(first_mask_line);
  ASSERT_TRUE(mask_record.ok()) << first_mask_line;
  const auto snapshot = metrics::MaskSnapshotOf(*mask_record);
  ASSERT_TRUE(snapshot.ok()) << snapshot.status().message();
  EXPECT_EQ(snapshot->masks.front().layer, "latent");

  // The Prometheus exposition, checked by Prometheus's own linter.
  auto metrics = client.Get("/metrics", auth);
  ASSERT_TRUE(metrics && metrics->status == 200);
  for (const char* name : {"cfsnav_updates_total", "cfsnav_update_seconds_bucket", "cfsnav_actor_live{actor=\"1\"} 1",
                           "cfsnav_ingest_refused_total{reason=\"non_finite\"}", "cfsnav_cfs_zero_fraction{layer="}) {
    EXPECT_NE(metrics->body.find(name), std::string::npos) << name << "\n" << metrics->body;
  }
  if (Have("promtool")) {
    const fs::path exposition = dir / "metrics.txt";
    std::ofstream(exposition) << metrics->body;
    EXPECT_EQ(Shell("promtool check metrics < '" + exposition.string() + "'", dir / "promtool.txt"), 0)
        << ReadFile(dir / "promtool.txt");
  } else {
    ADD_FAILURE() << "promtool (Debian package prometheus) is not installed: deploy/setup.sh installs it";
  }

  // The page in headless Chromium: after its scripts ran, the charts hold points and the actor
  // table has both actors, live; and a screenshot for people.
  ASSERT_TRUE(Have("chromium")) << "chromium is not installed: deploy/setup.sh installs it";
  // The token in the link's fragment, which the browser never sends: the page signs in with it.
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/#token=" + kToken;
  const std::string chromium =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --no-first-run "
      "--disable-background-networking --user-data-dir='" +
      (dir / "chromium").string() + "' --virtual-time-budget=6000 --window-size=1400,1300 ";
  const fs::path dom = dir / "dom.html";
  ASSERT_EQ(Shell(chromium + "--dump-dom '" + url + "'", dom), 0) << ReadFile(dom);
  const std::string page = ReadFile(dom);
  EXPECT_GT(NumberAfter(page, "data-points=\""), 0) << page;
  EXPECT_GT(NumberAfter(page, "data-mask-columns=\""), 0) << page;
  // Chart.js sizes every canvas it draws on.
  EXPECT_TRUE(std::regex_search(page, std::regex("<canvas[^>]*box-sizing: border-box"))) << "Chart.js did not run";
  int live_rows = 0;
  for (std::size_t at = 0; (at = page.find("<td class=\"live\">live</td>", at)) != std::string::npos; ++at) ++live_rows;
  EXPECT_EQ(live_rows, 2) << page;
  EXPECT_NE(page.find("<div id=\"error\"></div>"), std::string::npos) << "the page could not reach the learner";
  const fs::path shots = fs::path(CFSNAV_TEST_OUTPUT_DIR);
  fs::create_directories(shots);
  const fs::path png = shots / "dashboard.png";
  fs::remove(png);
  EXPECT_EQ(Shell(chromium + "--screenshot='" + png.string() + "' '" + url + "'", dir / "screenshot.log"), 0)
      << ReadFile(dir / "screenshot.log");
  EXPECT_TRUE(fs::exists(png) && fs::file_size(png) > 10000) << png;
  std::printf("dashboard screenshot: %s\n", png.c_str());

  EXPECT_EQ(launcher.Stop(), 0) << ReadFile(log);
  // The token is in no file of the run directory: config.pbtxt and the checkpoints' config
  // hold it redacted.
  EXPECT_NE(ReadFile(run / "config.pbtxt").find("access_token: \"<redacted>\""), std::string::npos);
  int checkpoints = 0;
  for (const auto& entry : fs::recursive_directory_iterator(run)) {
    if (!entry.is_regular_file()) continue;
    checkpoints += entry.path().extension() == ".pb";
    EXPECT_EQ(ReadFile(entry.path()).find(kToken), std::string::npos) << entry.path();
  }
  EXPECT_GT(checkpoints, 0);
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace cfsnav::testing
