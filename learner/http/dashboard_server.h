// The learner's HTTP endpoints (cpp-httplib), on a thread of their own:
//   GET /             the dashboard page (dashboard.html, compiled in): live charts and the
//                     actor table, polling the two JSON endpoints below
//   GET /chart.js     Chart.js from Debian's libjs-chart.js, read from disk at start
//   GET /metrics      the registry in the Prometheus text format
//   GET /api/status   {"status": <the latest metrics line>, "actors": [...]} (StatusSource)
//   GET /api/history?since=U   the metrics lines after update U (at most 2000 kept), as a list
//   GET /api/masks?since=U     the CFS mask lines after update U (common/metrics/mask_log.h; at
//                              most 1000 kept), as a list: the page's mask image
//   POST /login       the token as the whole body: 204 and the sign-in cookie when it is the
//                     token (the page's sign-in), else 401
// Bound to dashboard.bind_address:port (port 0: any free one; port() says which). With an
// access token (learner/http/access_token.h) every request for data (all but the page,
// Chart.js and the sign-in) needs it as a bearer token or the sign-in cookie, else 401; a token
// in the URL is not looked at. Query parameters are checked (a bad `since` is 400); a request
// body over kMaxRequestBodyBytes is refused (413). Start() and Stop() from one thread; the
// sources are called from the server's threads and must be thread-safe.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "common/metrics/registry.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace httplib {
class Server;
}

namespace cfsnav::learner::http {

inline constexpr std::size_t kMaxRequestBodyBytes = 4096;

struct DashboardSources {
  const metrics::Registry* registry = nullptr;
  std::function<void()> refresh_metrics;                  // before each /metrics scrape
  std::function<std::string()> status_json;               // the /api/status body
  std::function<std::string(int64_t)> history_json;       // the /api/history body for `since`
  std::function<std::string(int64_t)> mask_history_json;  // the /api/masks body for `since`
};

// The page GET / serves: dashboard.html with the list of the episodes' endings
// (common/metrics/episode_outcome.h) put in.
std::string DashboardPage();

class DashboardServer {
 public:
  explicit DashboardServer(DashboardSources sources);
  ~DashboardServer();

  // Binds and starts serving; kInvalidArgument naming dashboard.bind_address/port when the
  // address cannot be bound (in use, not local), or the token field (ResolveAccessToken).
  Status Start(const config::DashboardConfig& config);
  void Stop();
  int port() const { return port_; }

 private:
  DashboardSources sources_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::string chart_js_;
  int port_ = 0;
};

}  // namespace cfsnav::learner::http
