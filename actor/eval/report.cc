#include "actor/eval/report.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/util/json.h"

namespace cfsnav::actor::eval {
namespace {

std::string Format(const char* format, double a, double b = 0) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

// Mean ± std, or "-" when there is nothing to average (extra distance: no successful UAV).
std::string MeanStd(bool any, double mean, double std) { return any ? Format("%.2f ± %.2f", mean, std) : "-"; }

// The failure classes the tables and files report, in their order.
constexpr env::Outcome kFailures[] = {env::Outcome::kUavCollision,     env::Outcome::kObstacleCollision,
                                      env::Outcome::kSceneryCollision, env::Outcome::kGroundContact,
                                      env::Outcome::kLeftVolume,       env::Outcome::kTimeout};

std::string Vector(const Eigen::Vector3d& v) {
  return "[" + JsonNumber(v.x()) + "," + JsonNumber(v.y()) + "," + JsonNumber(v.z()) + "]";
}

}  // namespace

std::string PaperCells(const env::MetricsSummary& m) {
  return "| " + Format("%.1f", 100 * m.success_rate) + " | " + Format("%.1f", 100 * m.spl) + " | " +
         MeanStd(m.success_rate > 0, m.extra_distance_mean, m.extra_distance_std) + " | " +
         MeanStd(m.uavs > 0, m.speed_mean, m.speed_std) + " |";
}

std::string FailureCells(const env::MetricsSummary& m) {
  std::string cells = "|";
  for (const env::Outcome o : kFailures) cells += " " + Format("%.1f", 100 * m.rate(o)) + " |";
  return cells;
}

namespace {

// One row per policy that evaluated `column`: its label, then cells(summary).
void PolicyRows(const EvalColumn& column, const std::vector<PolicyResults>& policies,
                std::string (*cells)(const env::MetricsSummary&), std::ostringstream* out) {
  for (const PolicyResults& p : policies) {
    const auto it = p.by_scenario.find(column.scenario());
    if (it == p.by_scenario.end()) continue;
    *out << "| " << column.label() << " | " << p.label << " " << cells(it->second.summary) << "\n";
  }
}

}  // namespace

std::string MarkdownTables(const EvalSuite& suite, const std::vector<PolicyResults>& policies) {
  std::ostringstream out;
  for (const EvalTable& table : suite.table()) {
    out << "### " << table.title() << "\n\n";
    if (!table.caption().empty()) out << table.caption() << "\n\n";
    out << "| scenario | policy | success % | SPL % | extra distance (m) | average speed (m/s) |\n"
        << "|---|---|---|---|---|---|\n";
    for (const EvalColumn& column : table.column()) {
      PolicyRows(column, policies, PaperCells, &out);
      if (policies.size() == 2) {
        const auto a = policies[0].by_scenario.find(column.scenario()),
                   b = policies[1].by_scenario.find(column.scenario());
        if (a != policies[0].by_scenario.end() && b != policies[1].by_scenario.end()) {
          const env::MetricsSummary &x = a->second.summary, &y = b->second.summary;
          out << "| " << column.label() << " | delta (" << policies[1].label << " - " << policies[0].label << ") | "
              << Format("%+.1f", 100 * (y.success_rate - x.success_rate)) << " | "
              << Format("%+.1f", 100 * (y.spl - x.spl)) << " | "
              << Format("%+.2f", y.extra_distance_mean - x.extra_distance_mean) << " | "
              << Format("%+.2f", y.speed_mean - x.speed_mean) << " |\n";
        }
      }
    }
    out << "\n"
        << "How the other UAV-episodes ended (% of all):\n\n"
        << "| scenario | policy | UAV collision | obstacle collision | scenery collision | ground contact | "
           "left the volume | time-out |\n"
        << "|---|---|---|---|---|---|---|---|\n";
    for (const EvalColumn& column : table.column()) PolicyRows(column, policies, FailureCells, &out);
    out << "\n";
  }
  return out.str();
}

Status WriteResultsJson(const std::string& path, const std::vector<PolicyResults>& policies) {
  std::ofstream out(path);
  if (!out) return InvalidArgument(path + ": cannot write");
  out << "{\"policies\":[";
  for (std::size_t k = 0; k < policies.size(); ++k) {
    const PolicyResults& p = policies[k];
    out << (k ? "," : "") << "{\"label\":" << JsonQuote(p.label) << ",\"checkpoint\":" << JsonQuote(p.checkpoint)
        << ",\"updates\":" << p.updates << ",\"actions\":\"" << (p.stochastic ? "sampled" : "mean")
        << "\",\"scenarios\":[";
    bool first = true;
    for (const auto& [name, r] : p.by_scenario) {
      const env::MetricsSummary& m = r.summary;
      out << (first ? "" : ",") << "{\"scenario\":" << JsonQuote(name) << ",\"uav_episodes\":" << m.uavs
          << ",\"episodes\":" << m.episodes << ",\"success_rate\":" << JsonNumber(m.success_rate)
          << ",\"collision_rate\":" << JsonNumber(m.collision_rate);
      for (const env::Outcome o : kFailures) out << ",\"" << env::OutcomeName(o) << "_rate\":" << JsonNumber(m.rate(o));
      out << ",\"spl\":" << JsonNumber(m.spl) << ",\"extra_distance_mean\":" << JsonNumber(m.extra_distance_mean)
          << ",\"extra_distance_std\":" << JsonNumber(m.extra_distance_std)
          << ",\"speed_mean\":" << JsonNumber(m.speed_mean) << ",\"speed_std\":" << JsonNumber(m.speed_std)
          << ",\"seconds\":" << JsonNumber(r.seconds) << "}";
      first = false;
    }
    out << "]}";
  }
  out << "]}\n";
  return out ? Status::Ok() : InvalidArgument(path + ": write failed");
}

Status WriteResultsCsv(const std::string& path, const std::vector<PolicyResults>& policies) {
  std::ofstream out(path);
  if (!out) return InvalidArgument(path + ": cannot write");
  out << "policy,checkpoint,updates,actions,scenario,uav_episodes,episodes,success_rate,collision_rate";
  for (const env::Outcome o : kFailures) out << "," << env::OutcomeName(o) << "_rate";
  out << ",spl,extra_distance_mean,extra_distance_std,speed_mean,speed_std,seconds\n";
  for (const PolicyResults& p : policies) {
    for (const auto& [name, r] : p.by_scenario) {
      const env::MetricsSummary& m = r.summary;
      out << p.label << "," << p.checkpoint << "," << p.updates << "," << (p.stochastic ? "sampled" : "mean") << ","
          << name << "," << m.uavs << "," << m.episodes << "," << JsonNumber(m.success_rate) << ","
          << JsonNumber(m.collision_rate);
      for (const env::Outcome o : kFailures) out << "," << JsonNumber(m.rate(o));
      out << "," << JsonNumber(m.spl) << "," << JsonNumber(m.extra_distance_mean) << ","
          << JsonNumber(m.extra_distance_std) << "," << JsonNumber(m.speed_mean) << "," << JsonNumber(m.speed_std)
          << "," << JsonNumber(r.seconds) << "\n";
    }
  }
  return out ? Status::Ok() : InvalidArgument(path + ": write failed");
}

Status WriteEpisodesJsonl(const std::string& path, const std::vector<PolicyResults>& policies) {
  std::ofstream out(path);
  if (!out) return InvalidArgument(path + ": cannot write");
  for (const PolicyResults& p : policies) {
    for (const auto& [name, r] : p.by_scenario) {
      for (std::size_t k = 0; k < r.uavs.size() && k < r.flights.size(); ++k) {
        const env::UavEpisode& m = r.uavs[k];
        const UavFlight& f = r.flights[k];
        out << "{\"policy\":" << JsonQuote(p.label) << ",\"updates\":" << p.updates
            << ",\"scenario\":" << JsonQuote(name) << ",\"episode\":" << f.episode
            << ",\"episode_seed\":" << f.episode_seed << ",\"uav\":" << f.uav << ",\"start\":" << Vector(f.start)
            << ",\"goal\":" << Vector(f.goal) << ",\"outcome\":\"" << env::OutcomeName(m.outcome)
            << "\",\"path_length\":" << JsonNumber(m.path_length)
            << ",\"straight_line\":" << JsonNumber(m.straight_line) << ",\"flight_time\":" << JsonNumber(m.flight_time)
            << ",\"positions\":[";
        for (std::size_t s = 0; s < f.positions.size(); ++s) out << (s ? "," : "") << Vector(f.positions[s]);
        out << "]}\n";
      }
    }
  }
  return out ? Status::Ok() : InvalidArgument(path + ": write failed");
}

}  // namespace cfsnav::actor::eval
