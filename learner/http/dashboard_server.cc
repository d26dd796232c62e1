#include "learner/http/dashboard_server.h"

#include <httplib.h>

#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/metrics/episode_outcome.h"
#include "learner/http/access_token.h"
#include "learner/http/dashboard_page.h"

namespace cfsnav::learner::http {
namespace {

// Debian's libjs-chart.js (a UMD build that defines window.Chart).
constexpr const char* kChartJs = "/usr/share/javascript/chart.js/chart.min.js";

bool IsPublic(const httplib::Request& req) {
  return (req.method == "GET" && (req.path == "/" || req.path == "/chart.js")) ||
         (req.method == "POST" && req.path == "/login");
}

}  // namespace

std::string DashboardPage() {
  nlohmann::json endings = nlohmann::json::array();
  for (const metrics::Outcome o : metrics::kEndings)
    endings.push_back({metrics::EndingRateKey(o), metrics::OutcomeLabel(o)});
  std::string page = kDashboardPage;
  const std::string marker = "/*@CFSNAV_ENDINGS@*/[]";
  const std::size_t at = page.find(marker);
  if (at != std::string::npos) page.replace(at, marker.size(), endings.dump());
  return page;
}

DashboardServer::DashboardServer(DashboardSources sources) : sources_(std::move(sources)) {}

DashboardServer::~DashboardServer() { Stop(); }

Status DashboardServer::Start(const config::DashboardConfig& config) {
  std::ifstream chart(kChartJs);
  if (chart) {
    std::stringstream s;
    s << chart.rdbuf();
    chart_js_ = s.str();
  } else {
    spdlog::warn("dashboard: {} not found (Debian package libjs-chart.js): the page shows numbers only", kChartJs);
  }
  CFSNAV_ASSIGN_OR_RETURN(const std::string token, ResolveAccessToken(config));
  server_ = std::make_unique<httplib::Server>();
  // No route takes a body but the sign-in's: a larger one is refused (413) before it is read.
  server_->set_payload_max_length(kMaxRequestBodyBytes);
  server_->set_pre_routing_handler([token](const httplib::Request& req, httplib::Response& res) {
    // The page and Chart.js are files, not data (a <script> tag cannot send a header); the
    // sign-in checks the token it is given.
    if (token.empty() || IsPublic(req)) return httplib::Server::HandlerResponse::Unhandled;
    if (TokenMatches(PresentedToken(req.get_header_value("Authorization"), req.get_header_value("Cookie")), token)) {
      return httplib::Server::HandlerResponse::Unhandled;
    }
    res.status = 401;
    res.set_header("WWW-Authenticate", "Bearer");
    res.set_content("401: this dashboard needs its access token (Authorization: Bearer ..., or sign in on the page)\n",
                    "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  server_->Post("/login", [token](const httplib::Request& req, httplib::Response& res) {
    // The token is the whole body: never a parameter, which a URL could carry.
    if (token.empty() || !TokenMatches(req.body, token)) {
      res.status = 401;
      res.set_content("401: not the access token\n", "text/plain");
      return;
    }
    res.status = 204;
    res.set_header("Set-Cookie", SignInCookie(token));
  });
  server_->Get("/", [page = DashboardPage()](const httplib::Request&, httplib::Response& res) {
    res.set_content(page, "text/html; charset=utf-8");
  });
  server_->Get("/chart.js", [this](const httplib::Request&, httplib::Response& res) {
    if (chart_js_.empty()) {
      res.status = 404;
      res.set_content("// libjs-chart.js is not installed\n", "application/javascript");
      return;
    }
    res.set_content(chart_js_, "application/javascript");
  });
  server_->Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    if (sources_.refresh_metrics) sources_.refresh_metrics();
    res.set_content(sources_.registry->Text(), "text/plain; version=0.0.4");
  });
  server_->Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(sources_.status_json(), "application/json");
  });
  // /api/history and /api/masks: the kept lines after update `since` (absent: -1, all).
  const auto lines_after = [](const std::function<std::string(int64_t)>& source) {
    return [&source](const httplib::Request& req, httplib::Response& res) {
      int64_t since = -1;
      if (req.has_param("since")) {
        const std::string v = req.get_param_value("since");
        std::size_t used = 0;
        try {
          since = std::stoll(v, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != v.size() || since < -1) {
          res.status = 400;
          res.set_content("400: since = \"" + v.substr(0, 64) + "\": expected an update number\n", "text/plain");
          return;
        }
      }
      res.set_content(source(since), "application/json");
    };
  };
  server_->Get("/api/history", lines_after(sources_.history_json));
  server_->Get("/api/masks", lines_after(sources_.mask_history_json));
  const std::string& host = config.bind_address();
  if (config.port() == 0) {
    port_ = server_->bind_to_any_port(host);
    if (port_ <= 0) return InvalidArgument("dashboard.bind_address = \"" + host + "\": cannot listen there");
  } else {
    if (!server_->bind_to_port(host, config.port())) {
      return InvalidArgument("dashboard.port = " + std::to_string(config.port()) + " on \"" + host +
                             "\": cannot listen (in use? set dashboard.port, 0 for any free port)");
    }
    port_ = config.port();
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  return Status::Ok();
}

void DashboardServer::Stop() {
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace cfsnav::learner::http
