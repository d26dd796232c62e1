#include "actor/eval/study.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "common/config/config_loader.h"
#include "common/util/atomic_file.h"
#include "common/util/decimal.h"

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
  const StudyStatistics& st = s.statistics();
  if (st.min_seeds_for_verdict() < 2)
    return bad("statistics.min_seeds_for_verdict = " + std::to_string(st.min_seeds_for_verdict()) + ": must be >= 2");
  if (!(st.alpha() > 0 && st.alpha() <= 0.5))
    return bad("statistics.alpha = " + ShortestDecimal(st.alpha()) + ": must be in (0, 0.5]");
  if (!(st.failure_fraction() > 0 && st.failure_fraction() <= 1))
    return bad("statistics.failure_fraction = " + ShortestDecimal(st.failure_fraction()) + ": must be in (0, 1]");
  if (!(st.power_difference() > 0 && st.power_difference() <= 100))
    return bad("statistics.power_difference = " + ShortestDecimal(st.power_difference()) +
               ": must be in (0, 100] points");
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
std::string StudyLayout::JsonReport() const { return (fs::path(out_dir) / "study.json").string(); }
std::string StudyLayout::CsvReport() const { return (fs::path(out_dir) / "study.csv").string(); }
std::string StudyLayout::MarkdownReport() const { return (fs::path(out_dir) / "study.md").string(); }
std::string StudyLayout::AnswerReport() const { return (fs::path(out_dir) / "answers.md").string(); }
std::string StudyLayout::CurvesPlot() const { return (fs::path(out_dir) / "curves.png").string(); }
std::string StudyLayout::BarsPlot() const { return (fs::path(out_dir) / "bars.png").string(); }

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

Expected<StudyRunResult> LoadRunResult(const std::string& path, const std::string& method, uint64_t seed) {
  const Expected<std::string> text = ReadWholeFile(path);
  if (!text.ok()) return NotFound("study result " + text.status().message());
  return ParseRunResult(*text, path, method, seed);
}

Expected<StudyRunResult> ParseRunResult(std::string_view text, const std::string& path, const std::string& method,
                                        uint64_t seed) {
  StudyRunResult r;
  CFSNAV_RETURN_IF_ERROR(ParseTextProto(text, path, &r));
  const auto bad = [&](const std::string& what) { return InvalidArgument(path + ": " + what); };
  if (r.method() != method) return bad("method = \"" + r.method() + "\": the file is " + method + "'s");
  if (r.seed() != seed)
    return bad("seed = " + std::to_string(r.seed()) + ": the file is seed " + std::to_string(seed) + "'s");
  for (int i = 0; i < r.scenario_size(); ++i) {
    const StudyScenarioResult& s = r.scenario(i);
    const std::string field = "scenario[" + std::to_string(i) + "] (\"" + s.scenario() + "\").";
    if (s.uav_episodes() <= 0)
      return bad(field + "uav_episodes = " + std::to_string(s.uav_episodes()) + ": must be > 0");
    if (!(s.success() >= 0 && s.success() <= 1))
      return bad(field + "success = " + ShortestDecimal(s.success()) + ": must be in [0, 1]");
    if (!(s.spl() >= 0 && s.spl() <= 1))
      return bad(field + "spl = " + ShortestDecimal(s.spl()) + ": must be in [0, 1]");
  }
  return r;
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

}  // namespace cfsnav::actor::eval
