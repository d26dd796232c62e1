// Studies and their results made in memory for the study's unit tests (actor/eval/study_aggregate
// and study_report): two methods, a one-table suite, and runs with a success per scenario.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "eval_suite.pb.h"
#include "study.pb.h"

namespace cfsnav::testing {

using actor::eval::EvalSuite;
using actor::eval::Study;
using actor::eval::StudyMethod;
using actor::eval::StudyRunResult;
using actor::eval::StudyScenarioResult;

inline Study TwoMethods(std::vector<uint64_t> seeds) {
  Study s;
  s.set_name("t");
  for (const char* label : {"CFS", "SAC+RAE"}) {
    StudyMethod* m = s.add_method();
    m->set_label(label);
    m->set_config("configs/quickstart.pbtxt");
  }
  for (uint64_t seed : seeds) s.add_seeds(seed);
  s.set_max_updates(100);
  return s;
}

inline EvalSuite Scenarios(const std::vector<std::string>& names) {
  EvalSuite suite;
  auto* table = suite.add_table();
  table->set_title("Table I");
  for (const std::string& name : names) {
    auto* column = table->add_column();
    column->set_label(name);
    column->set_scenario(name);
  }
  return suite;
}

// One run's results: success (a fraction) per scenario, over 160 UAV-episodes each.
inline StudyRunResult Result(const std::string& method, uint64_t seed,
                             const std::vector<std::pair<std::string, double>>& success) {
  StudyRunResult r;
  r.set_method(method);
  r.set_seed(seed);
  for (const auto& [scenario, rate] : success) {
    StudyScenarioResult* s = r.add_scenario();
    s->set_scenario(scenario);
    s->set_uav_episodes(160);
    s->set_success(rate);
    s->set_spl(rate * 0.9);
    s->set_extra_distance(1);
    s->set_speed(1.3);
  }
  return r;
}

}  // namespace cfsnav::testing
