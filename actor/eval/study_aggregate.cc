#include "actor/eval/study_aggregate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "actor/eval/study.h"
#include "common/stats/moments.h"
#include "common/stats/power.h"

namespace cfsnav::actor::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One method's outcome of one seed in one scenario.
using SeedOutcomes = std::map<uint64_t, const StudyScenarioResult*>;

// The paired values of one measure (points) of two methods over the seeds both have.
struct Pairs {
  std::vector<double> a, b, differences;
};
template <typename Measure>
Pairs PairsOf(const SeedOutcomes& method, const SeedOutcomes& baseline, const Measure& measure) {
  Pairs p;
  for (const auto& [seed, r] : method) {
    const auto b = baseline.find(seed);
    if (b == baseline.end()) continue;
    p.a.push_back(measure(*r));
    p.b.push_back(measure(*b->second));
    p.differences.push_back(p.a.back() - p.b.back());
  }
  return p;
}

template <typename Measure>
std::vector<double> ValuesOf(const SeedOutcomes& outcomes, const Measure& measure) {
  std::vector<double> v;
  for (const auto& [seed, r] : outcomes) v.push_back(measure(*r));
  return v;
}

template <typename Measure>
Comparison Compare(const SeedOutcomes& method, const SeedOutcomes& baseline, const Measure& measure, bool paired,
                   const StudyStatistics& options) {
  Comparison c;
  c.paired = paired;
  const Pairs pairs = PairsOf(method, baseline, measure);
  const std::vector<double> a = ValuesOf(method, measure), b = ValuesOf(baseline, measure);
  c.correlation = stats::Correlation(pairs.a, pairs.b);
  c.seeds = static_cast<int>(paired ? pairs.differences.size() : std::min(a.size(), b.size()));
  c.difference = paired ? stats::MeanOfPairedDifferences(pairs.differences) : stats::DifferenceOfMeans(a, b);
  c.test.p = kNaN;
  c.p_adjusted = kNaN;
  if (c.seeds < options.min_seeds_for_verdict()) return c;  // verdict: too few seeds
  c.test = paired ? stats::PairedPermutationTest(pairs.differences) : stats::TwoSamplePermutationTest(a, b);
  return c;
}

// Adjusts the p-values of one measure's comparisons (one per scenario) as one family, then
// gives each its verdict.
void AdjustAndDecide(std::vector<Comparison*> family, const StudyStatistics& options) {
  std::vector<double> p;
  for (const Comparison* c : family) p.push_back(c->test.p);
  const std::vector<double> adjusted = stats::AdjustPValues(p, AdjustmentOf(options));
  for (std::size_t i = 0; i < family.size(); ++i) {
    Comparison& c = *family[i];
    c.p_adjusted = adjusted[i];
    if (!std::isfinite(c.test.p)) {
      c.verdict = Verdict::kTooFewSeeds;
    } else if (c.p_adjusted < options.alpha()) {
      c.verdict = c.difference.mean > 0 ? Verdict::kAhead : Verdict::kBehind;
    } else {
      c.verdict = Verdict::kNoDifference;
    }
  }
}

double SuccessPoints(const StudyScenarioResult& r) { return 100 * r.success(); }
double SplPoints(const StudyScenarioResult& r) { return 100 * r.spl(); }

}  // namespace

std::string_view TextOf(Verdict verdict) {
  switch (verdict) {
    case Verdict::kTooFewSeeds:
      return "too few seeds";
    case Verdict::kAhead:
      return "ahead";
    case Verdict::kBehind:
      return "behind";
    case Verdict::kNoDifference:
      return "no difference shown";
  }
  return "?";
}

stats::Adjustment AdjustmentOf(const StudyStatistics& options) {
  switch (options.adjustment()) {
    case StudyStatistics::HOLM:
      return stats::Adjustment::kHolm;
    case StudyStatistics::NONE:
      return stats::Adjustment::kNone;
    case StudyStatistics::BENJAMINI_HOCHBERG:
      break;
  }
  return stats::Adjustment::kBenjaminiHochberg;
}

Expected<StudyAggregate> Aggregate(const Study& study, const EvalSuite& suite,
                                   const std::vector<StudyRunResult>& results) {
  StudyAggregate out;
  out.options = study.statistics();
  std::vector<std::string> scenarios;
  for (const auto& table : suite.table()) {
    for (const auto& column : table.column()) {
      if (std::find(scenarios.begin(), scenarios.end(), column.scenario()) == scenarios.end())
        scenarios.push_back(column.scenario());
    }
  }
  if (scenarios.empty()) return InvalidArgument("the suite has no scenario to aggregate");
  if (!out.options.has_reference_scenario()) out.options.set_reference_scenario(scenarios.front());
  if (std::find(scenarios.begin(), scenarios.end(), out.options.reference_scenario()) == scenarios.end()) {
    return InvalidArgument("statistics.reference_scenario = \"" + out.options.reference_scenario() +
                           "\": not a scenario of the suite (its first is \"" + scenarios.front() + "\")");
  }
  // method -> scenario -> seed -> result; only the study's methods and seeds.
  const std::set<uint64_t> seeds(study.seeds().begin(), study.seeds().end());
  std::map<std::string, std::map<std::string, SeedOutcomes>> outcomes;
  for (const StudyMethod& m : study.method()) outcomes[m.label()];
  for (const StudyRunResult& r : results) {
    if (!outcomes.contains(r.method()) || !seeds.contains(r.seed())) continue;
    for (const StudyScenarioResult& s : r.scenario()) outcomes[r.method()][s.scenario()][r.seed()] = &s;
  }
  const std::string baseline = BaselineOf(study);
  const auto& reference = out.options.reference_scenario();

  // The pairing, decided over the whole suite for each compared method (AUTO), so that no
  // scenario picks the test that favours it.
  for (const StudyMethod& m : study.method()) {
    if (m.label() == baseline) continue;
    PairingDecision d{m.label(), 0, kNaN, kNaN, false, kNaN, false};
    double paired_variance = 0, unpaired_variance = 0;
    std::vector<double> correlations;
    int fewest_pairs = std::numeric_limits<int>::max();
    for (const std::string& scenario : scenarios) {
      const Pairs p = PairsOf(outcomes[m.label()][scenario], outcomes[baseline][scenario], SuccessPoints);
      const int n = static_cast<int>(p.differences.size());
      fewest_pairs = std::min(fewest_pairs, n);
      if (n < 2) continue;
      paired_variance += stats::Variance(p.differences);
      unpaired_variance += stats::Variance(p.a) + stats::Variance(p.b);
      const double r = stats::Correlation(p.a, p.b);
      if (std::isfinite(r)) correlations.push_back(r);
    }
    d.pairs = fewest_pairs;  // the suite has a scenario (checked above)
    if (unpaired_variance > 0) d.variance_ratio = paired_variance / unpaired_variance;
    d.median_correlation = Median(correlations);
    if (d.pairs >= 2) {
      const double alpha = out.options.alpha();
      const double paired_critical = stats::StudentTQuantile(1 - alpha / 2, d.pairs - 1);
      const double unpaired_critical = stats::StudentTQuantile(1 - alpha / 2, 2.0 * d.pairs - 2);
      d.break_even_ratio = (unpaired_critical / paired_critical) * (unpaired_critical / paired_critical);
      d.paired_test_reaches_alpha = d.pairs >= 62 || 2.0 / static_cast<double>(int64_t{1} << d.pairs) <= alpha;
    }
    switch (out.options.pairing()) {
      case StudyStatistics::PAIRED:
        d.paired = true;
        break;
      case StudyStatistics::UNPAIRED:
        d.paired = false;
        break;
      case StudyStatistics::AUTO:
        d.paired =
            std::isfinite(d.variance_ratio) && d.variance_ratio < d.break_even_ratio && d.paired_test_reaches_alpha;
        break;
    }
    out.pairing.push_back(d);
  }

  for (const std::string& scenario : scenarios) {
    ScenarioAggregate a{scenario, {}};
    for (const StudyMethod& method : study.method()) {
      const SeedOutcomes& here = outcomes[method.label()][scenario];
      const SeedOutcomes& at_reference = outcomes[method.label()][reference];
      MethodAggregate m;
      m.method = method.label();
      m.seeds = static_cast<int>(here.size());
      std::vector<stats::RateSample> success, spl;
      std::vector<double> success_points, extra, speed;
      m.worst_success = kNaN;
      for (const auto& [seed, r] : here) {
        success.push_back({r->success(), r->uav_episodes()});
        spl.push_back({r->spl(), r->uav_episodes()});
        success_points.push_back(SuccessPoints(*r));
        extra.push_back(r->extra_distance());
        speed.push_back(r->speed());
        if (!(SuccessPoints(*r) >= m.worst_success)) m.worst_success = SuccessPoints(*r), m.worst_seed = seed;
        const auto ref = at_reference.find(seed);
        if (ref == at_reference.end()) continue;
        ++m.failures.seeds;
        if (r->success() < out.options.failure_fraction() * ref->second->success()) ++m.failures.failed;
      }
      m.success = stats::Scaled(stats::RateWithInterval(success), 100);
      m.spl = stats::Scaled(stats::RateWithInterval(spl), 100);
      m.extra_distance = stats::MeanWithInterval(extra);
      m.speed = stats::MeanWithInterval(speed);
      m.success_sd = std::sqrt(stats::Variance(success_points));
      m.median_success = Median(success_points);
      m.failures.fraction = stats::ClopperPearsonInterval(m.failures.failed, m.failures.seeds);
      if (method.label() != baseline) {
        const auto decision = std::find_if(out.pairing.begin(), out.pairing.end(),
                                           [&](const PairingDecision& d) { return d.method == method.label(); });
        const SeedOutcomes& base = outcomes[baseline][scenario];
        m.compared = true;
        m.success_difference = Compare(here, base, SuccessPoints, decision->paired, out.options);
        m.spl_difference = Compare(here, base, SplPoints, decision->paired, out.options);
      }
      a.methods.push_back(std::move(m));
    }
    out.scenarios.push_back(std::move(a));
  }

  // Each compared method's measure over the suite's scenarios is one family.
  out.family_size = static_cast<int>(scenarios.size());
  for (std::size_t k = 0; k < static_cast<std::size_t>(study.method_size()); ++k) {
    if (study.method(static_cast<int>(k)).label() == baseline) continue;
    std::vector<Comparison*> success, spl;
    for (ScenarioAggregate& a : out.scenarios) {
      success.push_back(&a.methods[k].success_difference);
      spl.push_back(&a.methods[k].spl_difference);
    }
    AdjustAndDecide(success, out.options);
    AdjustAndDecide(spl, out.options);
  }
  return out;
}

std::vector<SeedsNeeded> SeedsNeededPerScenario(const StudyAggregate& aggregate) {
  std::vector<SeedsNeeded> out;
  const StudyStatistics& o = aggregate.options;
  for (const ScenarioAggregate& a : aggregate.scenarios) {
    double variance = 0;
    int methods = 0;
    for (const MethodAggregate& m : a.methods) {
      if (!std::isfinite(m.success_sd)) continue;
      variance += m.success_sd * m.success_sd;
      ++methods;
    }
    if (methods == 0) continue;
    const double sd = std::sqrt(variance / methods);
    out.push_back({a.scenario, sd, stats::SeedsForDifference(sd, o.power_difference(), o.alpha()),
                   stats::SeedsForDifference(sd, o.power_difference(), o.alpha() / aggregate.family_size)});
  }
  return out;
}

}  // namespace cfsnav::actor::eval
