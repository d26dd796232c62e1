#include "actor/eval/study.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "common/config/config_loader.h"
#include "common/util/atomic_file.h"

namespace cfsnav::actor::eval {
namespace {

namespace fs = std::filesystem;

bool SafeLabel(const std::string& label) {
  return !label.empty() &&
         label.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789+-_.") ==
             std::string::npos &&
         label != "." && label != "..";
}

}  // namespace

Expected<Study> LoadStudy(const std::string& path) {
  const Expected<std::string> text = ReadWholeFile(path);
  if (!text.ok()) return NotFound("study " + text.status().message());
  return ParseStudy(*text, path);
}

Expected<Study> ParseStudy(std::string_view text, const std::string& path) {
  Study s;
  CFSNAV_RETURN_IF_ERROR(ParseTextProto(text, path, &s));
  const auto bad = [&](const std::string& what) { return InvalidArgument(path + ": " + what); };
  if (!SafeLabel(s.name())) return bad("name = \"" + s.name() + "\": letters, digits and +-_. (required)");
  if (s.method_size() == 0) return bad("a study needs at least one method");
  std::set<std::string> labels, papers;
  for (int i = 0; i < s.method_size(); ++i) {
    const StudyMethod& m = s.method(i);
    const std::string field = "method[" + std::to_string(i) + "]";
    if (!SafeLabel(m.label())) return bad(field + ".label = \"" + m.label() + "\": letters, digits and +-_.");
    if (!labels.insert(m.label()).second) return bad(field + ".label = \"" + m.label() + "\": given twice");
    if (m.config().empty()) return bad(field + ".config: required (a training config file)");
    if (!m.paper().empty() && m.paper() != "CFS" && m.paper() != "SAC+RAE") {
      return bad(field + ".paper = \"" + m.paper() + "\": an unknown method of the paper (CFS or SAC+RAE)");
    }
  }
  if (!s.baseline().empty() && !labels.contains(s.baseline())) {
    return bad("baseline = \"" + s.baseline() + "\": an unknown method (not a method's label)");
  }
  if (s.seeds_size() == 0) return bad("a study needs at least one seed");
  std::set<uint64_t> seeds(s.seeds().begin(), s.seeds().end());
  if (seeds.size() != static_cast<std::size_t>(s.seeds_size())) return bad("seeds: a seed is given twice");
  if (s.max_updates() <= 0) return bad("max_updates = " + std::to_string(s.max_updates()) + ": must be > 0");
  if (s.has_episodes() && s.episodes() <= 0) return bad("episodes = " + std::to_string(s.episodes()) + ": must be > 0");
  if (s.parallel_runs() < 0) return bad("parallel_runs = " + std::to_string(s.parallel_runs()) + ": must be >= 0");
  if (s.eval_jobs() < 0) return bad("eval_jobs = " + std::to_string(s.eval_jobs()) + ": must be >= 0");
  if (s.bootstrap_samples() < 100)
    return bad("bootstrap_samples = " + std::to_string(s.bootstrap_samples()) + ": must be >= 100");
  const int domains = static_cast<int>(std::max(1, s.parallel_runs()));
  if (s.domain_base() < 0 || s.domain_base() + domains > 230) {
    return bad("domain_base = " + std::to_string(s.domain_base()) + ": domains up to domain_base + parallel_runs " +
               "must be within 0..230");
  }
  return s;
}

std::string StudyLayout::StudyFile() const { return (fs::path(out_dir) / "study.pbtxt").string(); }
std::string StudyLayout::RunDir(const std::string& label, uint64_t seed) const {
  return (fs::path(out_dir) / "runs" / label / ("seed" + std::to_string(seed))).string();
}
std::string StudyLayout::ResultFile(const std::string& label, uint64_t seed) const {
  return (fs::path(out_dir) / "eval" / label / ("seed" + std::to_string(seed) + ".pbtxt")).string();
}

StudyLayout LayoutOf(const Study& study) {
  return {study.out_dir().empty() ? (fs::path("runs/study") / study.name()).string() : study.out_dir()};
}

std::string BaselineOf(const Study& study) {
  return study.baseline().empty() ? study.method(study.method_size() - 1).label() : study.baseline();
}

std::string StudyIdentity(const Study& study) {
  Study identity;
  identity.set_name(study.name());
  *identity.mutable_method() = study.method();
  identity.mutable_set()->CopyFrom(study.set());
  return identity.SerializeAsString();
}

plot::MeanInterval BootstrapMean(const std::vector<double>& samples, int draws, uint64_t seed) {
  plot::MeanInterval out = plot::MeanWithInterval(samples);
  if (out.n <= 1) return out;
  std::vector<double> finite;
  for (double v : samples) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, finite.size() - 1);
  std::vector<double> means(static_cast<std::size_t>(draws));
  for (double& mean : means) {
    double sum = 0;
    for (std::size_t k = 0; k < finite.size(); ++k) sum += finite[pick(rng)];
    mean = sum / static_cast<double>(finite.size());
  }
  std::sort(means.begin(), means.end());
  const auto at = [&](double q) { return means[static_cast<std::size_t>(q * static_cast<double>(draws - 1))]; };
  out.low = at(0.025);
  out.high = at(0.975);
  return out;
}

RunQuality Quality(const std::vector<std::pair<int64_t, double>>& validations, double target,
                   const std::function<double(int64_t)>& wall_time_at) {
  RunQuality q;
  for (const auto& [update, success] : validations) {
    if (!q.reached) {
      if (success >= target) {
        q.reached = true;
        q.updates = update;
        q.seconds = wall_time_at(update);
        q.worst_after = success;
        q.validated_to = update;
      }
    } else if (update <= 3 * q.updates) {
      q.worst_after = std::min(q.worst_after, success);
      q.validated_to = update;
    }
  }
  return q;
}

double Median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::vector<ScenarioAggregate> Aggregate(const Study& study, const EvalSuite& suite,
                                         const std::vector<StudyRunResult>& results) {
  // (method, seed) -> scenario -> result
  std::map<std::pair<std::string, uint64_t>, std::map<std::string, const StudyScenarioResult*>> by_run;
  for (const StudyRunResult& r : results) {
    for (const StudyScenarioResult& s : r.scenario()) by_run[{r.method(), r.seed()}][s.scenario()] = &s;
  }
  const std::string baseline = BaselineOf(study);
  std::vector<ScenarioAggregate> out;
  std::set<std::string> seen;
  for (const auto& table : suite.table()) {
    for (const auto& column : table.column()) {
      if (!seen.insert(column.scenario()).second) continue;
      ScenarioAggregate a{column.scenario(), {}};
      const auto find = [&](const std::string& method, uint64_t seed) -> const StudyScenarioResult* {
        const auto run = by_run.find({method, seed});
        if (run == by_run.end()) return nullptr;
        const auto s = run->second.find(column.scenario());
        return s == run->second.end() ? nullptr : s->second;
      };
      for (const StudyMethod& method : study.method()) {
        MethodAggregate m;
        m.method = method.label();
        std::vector<double> success, spl, extra, speed, d_success, d_spl;
        for (uint64_t seed : study.seeds()) {
          const StudyScenarioResult* r = find(method.label(), seed);
          if (r == nullptr) continue;
          success.push_back(100 * r->success());
          spl.push_back(100 * r->spl());
          extra.push_back(r->extra_distance());
          speed.push_back(r->speed());
          const StudyScenarioResult* b = find(baseline, seed);
          if (method.label() != baseline && b != nullptr) {
            d_success.push_back(100 * (r->success() - b->success()));
            d_spl.push_back(100 * (r->spl() - b->spl()));
          }
        }
        m.seeds = static_cast<int>(success.size());
        m.success = plot::MeanWithInterval(success);
        m.spl = plot::MeanWithInterval(spl);
        m.extra_distance = plot::MeanWithInterval(extra);
        m.speed = plot::MeanWithInterval(speed);
        if (method.label() != baseline) {
          m.compared = true;
          m.success_difference = BootstrapMean(d_success, study.bootstrap_samples());
          m.spl_difference = BootstrapMean(d_spl, study.bootstrap_samples());
        }
        a.methods.push_back(std::move(m));
      }
      out.push_back(std::move(a));
    }
  }
  return out;
}

}  // namespace cfsnav::actor::eval
