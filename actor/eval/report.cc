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

// Extra distance and speed are over successful UAVs: none, nothing to show.
std::string MeanStd(const env::MetricsSummary& m, double mean, double std) {
  return m.success_rate > 0 ? Format("%.2f ± %.2f", mean, std) : "-";
}

}  // namespace

std::string PaperCells(const env::MetricsSummary& m) {
  return "| " + Format("%.1f", 100 * m.success_rate) + " | " + Format("%.1f", 100 * m.spl) + " | " +
         MeanStd(m, m.extra_distance_mean, m.extra_distance_std) + " | " + MeanStd(m, m.speed_mean, m.speed_std) + " |";
}

std::string MarkdownTables(const EvalSuite& suite, const std::vector<PolicyResults>& policies) {
  std::ostringstream out;
  for (const EvalTable& table : suite.table()) {
    out << "### " << table.title() << "\n\n";
    if (!table.caption().empty()) out << table.caption() << "\n\n";
    out << "| scenario | policy | success % | SPL % | extra distance (m) | average speed (m/s) |\n"
        << "|---|---|---|---|---|---|\n";
    for (const EvalColumn& column : table.column()) {
      for (const PolicyResults& p : policies) {
        const auto it = p.by_scenario.find(column.scenario());
        if (it == p.by_scenario.end()) continue;
        out << "| " << column.label() << " | " << p.label << " " << PaperCells(it->second.summary) << "\n";
      }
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
          << ",\"success_rate\":" << m.success_rate << ",\"collision_rate\":" << m.collision_rate
          << ",\"spl\":" << m.spl << ",\"extra_distance_mean\":" << m.extra_distance_mean
          << ",\"extra_distance_std\":" << m.extra_distance_std << ",\"speed_mean\":" << m.speed_mean
          << ",\"speed_std\":" << m.speed_std << ",\"seconds\":" << r.seconds << "}";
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
  out << "policy,checkpoint,updates,actions,scenario,uav_episodes,success_rate,collision_rate,spl,extra_distance_mean,"
         "extra_distance_std,speed_mean,speed_std,seconds\n";
  for (const PolicyResults& p : policies) {
    for (const auto& [name, r] : p.by_scenario) {
      const env::MetricsSummary& m = r.summary;
      out << p.label << "," << p.checkpoint << "," << p.updates << "," << (p.stochastic ? "sampled" : "mean") << ","
          << name << "," << m.uavs << "," << m.success_rate << "," << m.collision_rate << "," << m.spl << ","
          << m.extra_distance_mean << "," << m.extra_distance_std << "," << m.speed_mean << "," << m.speed_std << ","
          << r.seconds << "\n";
    }
  }
  return out ? Status::Ok() : InvalidArgument(path + ": write failed");
}

}  // namespace cfsnav::actor::eval
