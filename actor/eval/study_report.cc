#include "actor/eval/study_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "actor/eval/study.h"
#include "common/util/decimal.h"

namespace cfsnav::actor::eval {
namespace {

using Json = nlohmann::ordered_json;

std::string Format(const char* format, double v) {
  char text[64];
  std::snprintf(text, sizeof(text), format, v);
  return text;
}

std::string Cell(const stats::MeanInterval& m, int digits) {
  if (m.n == 0) return "-";
  char text[96];
  if (m.n == 1) {
    std::snprintf(text, sizeof(text), "%.*f", digits, m.mean);
  } else {
    std::snprintf(text, sizeof(text), "%.*f [%.*f, %.*f]", digits, m.mean, digits, m.low, digits, m.high);
  }
  return text;
}

// "90.6 [89.1, 91.7] | 83.8 [82.4, 84.8] | 0.59 [0.56, 0.62] | 0.82 [0.79, 0.84]": success and
// SPL (%), extra distance and speed, each with its interval.
std::string MetricCells(const MethodAggregate& m) {
  return Cell(m.success, 1) + " | " + Cell(m.spl, 1) + " | " + Cell(m.extra_distance, 2) + " | " + Cell(m.speed, 2);
}

std::string PValue(double p) {
  if (!std::isfinite(p)) return "-";
  return p < 0.001 ? "< 0.001" : Format("%.3f", p);
}

// The first label the suite gives each scenario.
std::map<std::string, std::string> LabelsOf(const EvalSuite& suite) {
  std::map<std::string, std::string> labels;
  for (const auto& table : suite.table()) {
    for (const auto& column : table.column()) labels.emplace(column.scenario(), column.label());
  }
  return labels;
}

std::string TestName(const Comparison& c) {
  return c.paired ? "permutation (sign flips of the paired differences)" : "permutation (relabelings of the seeds)";
}

std::string HowToRead(const Study& study, const StudyAggregate& a) {
  const StudyStatistics& o = a.options;
  std::ostringstream md;
  md << "How to read it:\n"
     << "- Success and SPL (%): the mean over seeds [95 % logit-t interval: the t interval of the seeds' log-odds, "
        "mapped back, so it stays inside [0, 100]]. Extra distance (m) and speed (m/s): the mean [95 % t interval]. "
        "Paper: the paper's value.\n";
  if (study.method_size() < 2) return md.str();
  md << "- Against " << BaselineOf(study)
     << ": the difference of the means in points [95 % interval: paired-t or welch-t, as named]; p: the exact "
        "permutation test over seeds, adjusted ("
     << stats::NameOf(AdjustmentOf(o)) << ") over the suite's " << a.family_size
     << " scenarios, one family per method and measure. A verdict (ahead, behind) where the adjusted p < "
     << ShortestDecimal(o.alpha()) << "; none with fewer than " << o.min_seeds_for_verdict()
     << " seeds on a side (too few seeds).\n";
  for (const PairingDecision& d : a.pairing) {
    md << "- Pairing by seed, " << d.method << ": " << (d.paired ? "paired" : "unpaired");
    if (std::isfinite(d.variance_ratio)) {
      md << " (over the suite the paired differences' variance is " << Format("%.2f", d.variance_ratio)
         << " of the unpaired one, median r of the paired seeds " << Format("%.2f", d.median_correlation) << "; "
         << d.pairs << " pairs pay for the degrees of freedom they lose below " << Format("%.2f", d.break_even_ratio)
         << ", and their exact test's smallest p is "
         << (d.pairs < 62 ? Format("%.3g", 2.0 / static_cast<double>(int64_t{1} << d.pairs)) : std::string("~0"))
         << (d.paired_test_reaches_alpha ? "" : ", which cannot reach alpha") << ")";
    } else {
      md << " (no scenario has 2 paired seeds that spread: nothing to compare)";
    }
    md << (o.pairing() == StudyStatistics::AUTO ? "" : ", as the study asks") << ".\n";
  }
  md << "- By chance alone: with no adjustment, " << a.family_size << " scenarios at alpha "
     << ShortestDecimal(o.alpha()) << " give " << Format("%.2f", a.family_size * o.alpha())
     << " false verdicts in expectation where nothing differs. ";
  switch (AdjustmentOf(o)) {
    case stats::Adjustment::kBenjaminiHochberg:
      md << "Benjamini-Hochberg keeps the expected share of false verdicts among the verdicts at "
         << ShortestDecimal(o.alpha()) << ".\n";
      break;
    case stats::Adjustment::kHolm:
      md << "Holm keeps the chance of any false verdict at " << ShortestDecimal(o.alpha()) << ".\n";
      break;
    case stats::Adjustment::kNone:
      md << "No adjustment is made here.\n";
      break;
  }
  return md.str();
}

std::string FailuresMarkdown(const EvalSuite& suite, const StudyAggregate& a) {
  const StudyStatistics& o = a.options;
  const auto labels = LabelsOf(suite);
  std::ostringstream md;
  md << "\n## Seeds that fail\n\n"
     << "A seed fails a scenario when its success there is below " << ShortestDecimal(o.failure_fraction())
     << " x its own success in the reference scenario (" << labels.at(o.reference_scenario()) << ", `"
     << o.reference_scenario()
     << "`). The fraction of seeds that fail [95 % Clopper-Pearson interval], the median and the worst seed. In "
        "an unseen background it singles out the seeds that fail there; where the scenario is harder for every "
        "seed (obstacles in the path, circles) it says how many lose more than that share.\n\n"
     << "| Scenario | Method | Seeds that fail | Fraction (%) | Median success (%) | Worst seed: success (%) |\n"
     << "|---|---|---|---|---|---|\n";
  for (const ScenarioAggregate& s : a.scenarios) {
    if (s.scenario == o.reference_scenario()) continue;
    for (const MethodAggregate& m : s.methods) {
      if (m.seeds == 0) continue;
      char row[512];
      std::snprintf(row, sizeof(row), "| `%s` | %s | %d of %d | %.0f [%.0f, %.0f] | %.1f | seed %llu: %.1f |\n",
                    s.scenario.c_str(), m.method.c_str(), m.failures.failed, m.failures.seeds,
                    m.failures.seeds > 0 ? 100.0 * m.failures.failed / m.failures.seeds : 0.0,
                    100 * m.failures.fraction.low, 100 * m.failures.fraction.high, m.median_success,
                    static_cast<unsigned long long>(m.worst_seed), m.worst_success);
      md << row;
    }
  }
  return md.str();
}

Json IntervalJson(const stats::MeanInterval& m) {
  return {{"mean", m.mean}, {"low", m.low}, {"high", m.high}, {"n", m.n}, {"interval", stats::NameOf(m.method)}};
}

Json ComparisonJson(const Comparison& c, const StudyStatistics& o) {
  return {{"paired", c.paired},
          {"seeds", c.seeds},
          {"difference", IntervalJson(c.difference)},
          {"test", TestName(c)},
          {"exact", c.test.exact},
          {"relabelings", c.test.relabelings},
          {"p", c.test.p},
          {"p_adjusted", c.p_adjusted},
          {"adjustment", stats::NameOf(AdjustmentOf(o))},
          {"correlation", c.correlation},
          {"verdict", TextOf(c.verdict)}};
}

}  // namespace

const PaperResult* PaperOf(const EvalColumn& column, const StudyMethod& method) {
  for (const PaperResult& p : column.paper()) {
    if (!method.paper().empty() && p.method() == method.paper()) return &p;
  }
  return nullptr;
}

std::string ReportMarkdown(const Study& study, const EvalSuite& suite, const StudyAggregate& a) {
  std::map<std::string, const ScenarioAggregate*> by_scenario;
  for (const ScenarioAggregate& s : a.scenarios) by_scenario[s.scenario] = &s;
  std::ostringstream md;
  md << "# Study \"" << study.name() << "\"\n\n"
     << study.seeds_size() << " training seeds per method, " << study.max_updates() << " updates each; "
     << suite.episodes() << " episode(s) per scenario, evaluation seed " << suite.seed() << ".\n\n"
     << HowToRead(study, a);
  const std::string baseline = BaselineOf(study);
  for (const auto& table : suite.table()) {
    md << "\n## " << table.title() << "\n\n"
       << "| Scenario | Method | Seeds | Success (%) | SPL (%) | Extra distance (m) | Average speed (m/s) | Paper "
          "success (%) | Paper SPL (%) |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& column : table.column()) {
      const ScenarioAggregate& s = *by_scenario.at(column.scenario());
      for (std::size_t k = 0; k < s.methods.size(); ++k) {
        const MethodAggregate& m = s.methods[k];
        const PaperResult* paper = PaperOf(column, study.method(static_cast<int>(k)));
        char paper_cells[64] = "| - | - |";
        if (paper != nullptr)
          std::snprintf(paper_cells, sizeof(paper_cells), "| %.1f | %.1f |", paper->success(), paper->spl());
        md << "| " << column.label() << " | " << m.method << " | " << m.seeds << " | " << MetricCells(m) << " "
           << paper_cells << "\n";
      }
    }
    if (study.method_size() < 2) continue;
    md << "\nAgainst " << baseline << ":\n\n"
       << "| Scenario | Comparison | Seeds | Success difference (points) | p | p adjusted | Verdict | SPL difference "
          "(points) | SPL p adjusted | r of paired seeds |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& column : table.column()) {
      for (const MethodAggregate& m : by_scenario.at(column.scenario())->methods) {
        if (!m.compared) continue;
        const Comparison& c = m.success_difference;
        md << "| " << column.label() << " | " << m.method << " - " << baseline << " | " << c.seeds << " | "
           << Cell(c.difference, 1) << " " << stats::NameOf(c.difference.method) << " | " << PValue(c.test.p) << " | "
           << PValue(c.p_adjusted) << " | "
           << (c.verdict == Verdict::kTooFewSeeds ? "too few seeds" : TextOf(c.verdict)) << " | "
           << Cell(m.spl_difference.difference, 1) << " | " << PValue(m.spl_difference.p_adjusted) << " | "
           << (std::isfinite(c.correlation) ? Format("%.2f", c.correlation) : "-") << " |\n";
      }
    }
  }
  md << FailuresMarkdown(suite, a) << SeedsNeededMarkdown(a);
  return md.str();
}

std::string AnswerMarkdown(const Study& study, const EvalSuite& suite, const StudyAggregate& a) {
  std::map<std::string, const ScenarioAggregate*> by_scenario;
  for (const ScenarioAggregate& s : a.scenarios) by_scenario[s.scenario] = &s;
  const std::string baseline = BaselineOf(study);
  std::ostringstream md;
  md << "| Table | Scenario | Method | Seeds | Success (%) | SPL (%) | Extra distance (m) | Average speed (m/s) | "
        "Paper success / SPL (%) | "
     << (study.method_size() > 1 ? "Success against " + baseline + " (points, verdict)" : std::string("-"))
     << " |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& table : suite.table()) {
    const std::string name = table.title().substr(0, table.title().find(':'));
    for (const auto& column : table.column()) {
      bool in_paper = false;
      for (int k = 0; k < study.method_size(); ++k) in_paper |= PaperOf(column, study.method(k)) != nullptr;
      if (!in_paper) continue;
      const ScenarioAggregate& s = *by_scenario.at(column.scenario());
      for (std::size_t k = 0; k < s.methods.size(); ++k) {
        const MethodAggregate& m = s.methods[k];
        const PaperResult* paper = PaperOf(column, study.method(static_cast<int>(k)));
        char paper_cell[32] = "-";
        if (paper != nullptr)
          std::snprintf(paper_cell, sizeof(paper_cell), "%.1f / %.1f", paper->success(), paper->spl());
        std::string against = "-";
        if (m.compared) {
          const Comparison& c = m.success_difference;
          const std::string_view verdict = c.verdict == Verdict::kTooFewSeeds ? "too few seeds" : TextOf(c.verdict);
          against = Cell(c.difference, 1) + ", " + std::string(verdict);
        }
        md << "| " << name << " | " << column.label() << " | " << m.method << " | " << m.seeds << " | "
           << MetricCells(m) << " | " << paper_cell << " | " << against << " |\n";
      }
    }
  }
  return md.str();
}

std::string SeedsNeededMarkdown(const StudyAggregate& a) {
  const StudyStatistics& o = a.options;
  const std::vector<SeedsNeeded> needed = SeedsNeededPerScenario(a);
  std::ostringstream md;
  md << "\n## Seeds needed\n\n"
     << "Seeds per method to detect a difference of " << ShortestDecimal(o.power_difference())
     << " points of success at 80 % power: a two-sided two-sample test at alpha " << ShortestDecimal(o.alpha())
     << ", and at alpha / " << a.family_size
     << " for the suite as one family (Bonferroni), from the seeds' standard deviation measured here (pooled over the "
        "methods). A scenario whose seeds spread widely (a seed that fails) needs many.\n\n"
     << "| Scenario | Seeds' SD (points) | Seeds per method | With the suite as one family |\n|---|---|---|---|\n";
  const auto count = [](int n) { return n < 0 ? std::string("> 100000") : std::to_string(n); };
  std::vector<double> seeds;
  for (const SeedsNeeded& s : needed) {
    md << "| `" << s.scenario << "` | " << Format("%.1f", s.sd) << " | " << count(s.seeds) << " | "
       << count(s.seeds_family_wise) << " |\n";
    seeds.push_back(s.seeds < 0 ? 1e9 : s.seeds);
  }
  if (!seeds.empty()) {
    std::sort(seeds.begin(), seeds.end());
    md << "\nMedian over the scenarios: " << Format("%.0f", Median(seeds))
       << " seeds per method; most: " << (seeds.back() >= 1e9 ? std::string("> 100000") : Format("%.0f", seeds.back()))
       << ".\n";
  }
  return md.str();
}

std::string ReportJson(const Study& study, const std::vector<StudyRunResult>& results, const StudyAggregate& a) {
  const StudyStatistics& o = a.options;
  Json pairing = Json::array();
  for (const PairingDecision& d : a.pairing) {
    pairing.push_back({{"method", d.method},
                       {"paired", d.paired},
                       {"variance_ratio", d.variance_ratio},
                       {"median_correlation", d.median_correlation}});
  }
  Json runs = Json::array();
  for (const StudyRunResult& r : results) {
    Json scenarios = Json::object();
    for (const StudyScenarioResult& s : r.scenario()) {
      scenarios[s.scenario()] = {{"uav_episodes", s.uav_episodes()},
                                 {"success", s.success()},
                                 {"spl", s.spl()},
                                 {"extra_distance", s.extra_distance()},
                                 {"speed", s.speed()}};
    }
    runs.push_back({{"method", r.method()},
                    {"seed", r.seed()},
                    {"checkpoint", r.checkpoint()},
                    {"updates", r.updates()},
                    {"scenarios", std::move(scenarios)}});
  }
  Json scenarios = Json::array();
  for (const ScenarioAggregate& scenario : a.scenarios) {
    Json methods = Json::array();
    for (const MethodAggregate& m : scenario.methods) {
      Json method = {{"method", m.method},
                     {"seeds", m.seeds},
                     {"success", IntervalJson(m.success)},
                     {"spl", IntervalJson(m.spl)},
                     {"extra_distance", IntervalJson(m.extra_distance)},
                     {"speed", IntervalJson(m.speed)},
                     {"median_success", m.median_success},
                     {"worst_success", m.worst_success},
                     {"worst_seed", m.worst_seed},
                     {"failing_seeds",
                      {{"failed", m.failures.failed},
                       {"seeds", m.failures.seeds},
                       {"low", m.failures.fraction.low},
                       {"high", m.failures.fraction.high},
                       {"interval", "clopper-pearson"}}}};
      if (m.compared) {
        method["success_difference"] = ComparisonJson(m.success_difference, o);
        method["spl_difference"] = ComparisonJson(m.spl_difference, o);
      }
      methods.push_back(std::move(method));
    }
    scenarios.push_back({{"scenario", scenario.scenario}, {"methods", std::move(methods)}});
  }
  Json needed = Json::array();
  for (const SeedsNeeded& n : SeedsNeededPerScenario(a)) {
    needed.push_back(
        {{"scenario", n.scenario}, {"sd", n.sd}, {"seeds", n.seeds}, {"seeds_family_wise", n.seeds_family_wise}});
  }
  const Json report = {{"study", study.name()},
                       {"baseline", BaselineOf(study)},
                       {"max_updates", study.max_updates()},
                       {"statistics",
                        {{"min_seeds_for_verdict", o.min_seeds_for_verdict()},
                         {"alpha", o.alpha()},
                         {"adjustment", stats::NameOf(AdjustmentOf(o))},
                         {"family_size", a.family_size},
                         {"chance_verdicts_unadjusted", a.family_size * o.alpha()},
                         {"reference_scenario", o.reference_scenario()},
                         {"failure_fraction", o.failure_fraction()},
                         {"pairing", std::move(pairing)}}},
                       {"runs", std::move(runs)},
                       {"scenarios", std::move(scenarios)},
                       {"seeds_needed", {{"difference", o.power_difference()}, {"power", 0.8}, {"scenarios", needed}}}};
  // Labels and paths are the study's own text: a byte that is not UTF-8 is replaced, not fatal.
  return report.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string ReportCsv(const StudyAggregate& a) {
  std::ostringstream c;
  c << "scenario,method,seeds";
  for (const char* name : {"success", "spl", "extra_distance", "speed", "success_difference", "spl_difference"}) {
    c << "," << name << "_mean," << name << "_low," << name << "_high";
  }
  c << ",success_p,success_p_adjusted,success_verdict,spl_p,spl_p_adjusted,failing_seeds,median_success,"
       "worst_success\n";
  const auto cells = [&c](const stats::MeanInterval& m) {
    c << "," << ShortestDecimal(m.mean) << "," << ShortestDecimal(m.low) << "," << ShortestDecimal(m.high);
  };
  for (const ScenarioAggregate& s : a.scenarios) {
    for (const MethodAggregate& m : s.methods) {
      c << "\"" << s.scenario << "\"," << m.method << "," << m.seeds;
      for (const auto* v : {&m.success, &m.spl, &m.extra_distance, &m.speed}) cells(*v);
      if (m.compared) {
        cells(m.success_difference.difference);
        cells(m.spl_difference.difference);
        c << "," << ShortestDecimal(m.success_difference.test.p) << ","
          << ShortestDecimal(m.success_difference.p_adjusted) << "," << TextOf(m.success_difference.verdict) << ","
          << ShortestDecimal(m.spl_difference.test.p) << "," << ShortestDecimal(m.spl_difference.p_adjusted);
      } else {
        c << ",,,,,,,,,,,";
      }
      c << "," << m.failures.failed << "," << ShortestDecimal(m.median_success) << ","
        << ShortestDecimal(m.worst_success) << "\n";
    }
  }
  return c.str();
}

}  // namespace cfsnav::actor::eval
