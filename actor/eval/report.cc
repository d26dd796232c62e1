#include "actor/eval/report.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/metrics/episode_outcome.h"
#include "common/util/decimal.h"

namespace cfsnav::actor::eval {
namespace {

std::string Format(const char* format, double a, double b = 0) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

// Mean ± std, or "-" when there is nothing to average (extra distance: no successful UAV).
std::string MeanStd(bool any, double mean, double std) { return any ? Format("%.2f ± %.2f", mean, std) : "-"; }

using Json = nlohmann::ordered_json;

Json Vector(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

// Labels, paths and scenario names are the user's text: a byte that is not UTF-8 is replaced.
std::string Dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

// The document written whole; the error names `path`.
Status WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) return InvalidArgument(path + ": cannot write");
  out << text;
  return out ? Status::Ok() : InvalidArgument(path + ": write failed");
}

}  // namespace

std::string PaperCells(const env::MetricsSummary& m) {
  return "| " + Format("%.1f", 100 * m.success_rate) + " | " + Format("%.1f", 100 * m.spl) + " | " +
         MeanStd(m.success_rate > 0, m.extra_distance_mean, m.extra_distance_std) + " | " +
         MeanStd(m.uavs > 0, m.speed_mean, m.speed_std) + " |";
}

std::string FailureCells(const env::MetricsSummary& m) {
  std::string cells = "|";
  for (const metrics::Outcome o : metrics::kEndings) cells += " " + Format("%.1f", 100 * m.rate(o)) + " |";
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
        << "| scenario | policy |";
    for (const metrics::Outcome o : metrics::kEndings) out << " " << metrics::OutcomeLabel(o) << " |";
    out << "\n|---|---|";
    for (std::size_t k = 0; k < metrics::kEndings.size(); ++k) out << "---|";
    out << "\n";
    for (const EvalColumn& column : table.column()) PolicyRows(column, policies, FailureCells, &out);
    out << "\n";
  }
  return out.str();
}

Status WriteResultsJson(const std::string& path, const std::vector<PolicyResults>& policies) {
  Json list = Json::array();
  for (const PolicyResults& p : policies) {
    Json scenarios = Json::array();
    for (const auto& [name, r] : p.by_scenario) {
      const env::MetricsSummary& m = r.summary;
      Json scenario = {{"scenario", name},
                       {"uav_episodes", m.uavs},
                       {"episodes", m.episodes},
                       {"success_rate", m.success_rate},
                       {"collision_rate", m.collision_rate}};
      for (const metrics::Outcome o : metrics::kEndings) scenario[metrics::EndingRateKey(o)] = m.rate(o);
      scenario["spl"] = m.spl;
      scenario["extra_distance_mean"] = m.extra_distance_mean;
      scenario["extra_distance_std"] = m.extra_distance_std;
      scenario["speed_mean"] = m.speed_mean;
      scenario["speed_std"] = m.speed_std;
      scenario["seconds"] = r.seconds;
      scenarios.push_back(std::move(scenario));
    }
    list.push_back({{"label", p.label},
                    {"checkpoint", p.checkpoint},
                    {"updates", p.updates},
                    {"actions", p.stochastic ? "sampled" : "mean"},
                    {"scenarios", std::move(scenarios)}});
  }
  return WriteText(path, Dump({{"policies", std::move(list)}}) + "\n");
}

Status WriteResultsCsv(const std::string& path, const std::vector<PolicyResults>& policies) {
  std::ostringstream out;
  out << "policy,checkpoint,updates,actions,scenario,uav_episodes,episodes,success_rate,collision_rate";
  for (const metrics::Outcome o : metrics::kEndings) out << "," << metrics::EndingRateKey(o);
  out << ",spl,extra_distance_mean,extra_distance_std,speed_mean,speed_std,seconds\n";
  for (const PolicyResults& p : policies) {
    for (const auto& [name, r] : p.by_scenario) {
      const env::MetricsSummary& m = r.summary;
      out << p.label << "," << p.checkpoint << "," << p.updates << "," << (p.stochastic ? "sampled" : "mean") << ","
          << name << "," << m.uavs << "," << m.episodes << "," << ShortestDecimal(m.success_rate) << ","
          << ShortestDecimal(m.collision_rate);
      for (const metrics::Outcome o : metrics::kEndings) out << "," << ShortestDecimal(m.rate(o));
      out << "," << ShortestDecimal(m.spl) << "," << ShortestDecimal(m.extra_distance_mean) << ","
          << ShortestDecimal(m.extra_distance_std) << "," << ShortestDecimal(m.speed_mean) << ","
          << ShortestDecimal(m.speed_std) << "," << ShortestDecimal(r.seconds) << "\n";
    }
  }
  return WriteText(path, out.str());
}

Status WriteEpisodesJsonl(const std::string& path, const std::vector<PolicyResults>& policies) {
  std::ofstream out(path);  // line by line: a suite's flights run to tens of MB
  if (!out) return InvalidArgument(path + ": cannot write");
  for (const PolicyResults& p : policies) {
    for (const auto& [name, r] : p.by_scenario) {
      for (std::size_t k = 0; k < r.uavs.size() && k < r.flights.size(); ++k) {
        const env::UavEpisode& m = r.uavs[k];
        const UavFlight& f = r.flights[k];
        Json positions = Json::array();
        for (const Eigen::Vector3d& position : f.positions) positions.push_back(Vector(position));
        out << Dump({{"policy", p.label},
                     {"updates", p.updates},
                     {"scenario", name},
                     {"episode", f.episode},
                     {"episode_seed", f.episode_seed},
                     {"uav", f.uav},
                     {"start", Vector(f.start)},
                     {"goal", Vector(f.goal)},
                     {"outcome", metrics::OutcomeName(m.outcome)},
                     {"path_length", m.path_length},
                     {"straight_line", m.straight_line},
                     {"flight_time", m.flight_time},
                     {"positions", std::move(positions)}})
            << "\n";
      }
    }
  }
  return out ? Status::Ok() : InvalidArgument(path + ": write failed");
}

std::string EvalOutputLayout::ResultsJson() const { return (std::filesystem::path(out_dir) / "results.json").string(); }
std::string EvalOutputLayout::ResultsCsv() const { return (std::filesystem::path(out_dir) / "results.csv").string(); }
std::string EvalOutputLayout::Episodes() const { return (std::filesystem::path(out_dir) / "episodes.jsonl").string(); }
std::string EvalOutputLayout::TablesPlot() const { return (std::filesystem::path(out_dir) / "tables.png").string(); }
std::string EvalOutputLayout::CheckpointsPlot() const {
  return (std::filesystem::path(out_dir) / "checkpoints.png").string();
}

}  // namespace cfsnav::actor::eval
