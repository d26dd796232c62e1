#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "actor/eval/evaluate.h"
#include "actor/eval/report.h"
#include "common/checkpoint/checkpoint_policy.h"
#include "common/checkpoint/checkpoint_store.h"
#include "common/config/config_text.h"
#include "common/policy/policy.h"
#include "common/policy/policy_spec.h"

namespace cfsnav::actor::eval {
namespace {

namespace fs = std::filesystem;

config::Config Small() {
  config::Config c;
  c.mutable_env()->set_num_uavs(3);
  c.mutable_env()->set_max_episode_steps(12);
  c.mutable_camera()->set_width(16);
  c.mutable_camera()->set_height(16);
  c.mutable_camera()->set_frame_stack(1);
  c.mutable_camera()->set_backend(config::CameraConfig::RAYCAST);
  c.mutable_network()->set_hidden_dim(16);
  c.mutable_network()->set_num_filters(4);
  c.mutable_network()->mutable_cfs()->set_mlp_hidden(8);
  return c;
}

EvalRequest Request(const config::Config& c, int jobs) {
  policy::Policy p(policy::PolicySpecFromConfig(c));
  p.Init(3);
  EvalRequest r;
  r.config = c;
  r.scenario = "playground/cube:2";
  nn::FlattenValues(p.Parameters(), &r.policy);
  r.fingerprint = p.fingerprint();
  r.episodes = 4;
  r.seed = 5;
  r.jobs = jobs;
  return r;
}

EvalRequest Request(const config::Config& c, int jobs, bool stochastic) {
  EvalRequest r = Request(c, jobs);
  r.stochastic = stochastic;
  return r;
}

// Same request, same numbers, whatever the number of worker processes; sampled actions too,
// which are seeded per episode.
TEST(EvaluateTest, ResultsDoNotDependOnTheNumberOfWorkers) {
  const config::Config c = Small();
  for (const bool stochastic : {false, true}) {
    SCOPED_TRACE(stochastic ? "stochastic" : "deterministic");
    auto one = EvaluateScenario(Request(c, 1, stochastic));
    int calls = 0, last = 0;
    auto two = EvaluateScenario(Request(c, 2, stochastic), [&](int done, int total) {
      ++calls;
      last = done;
      EXPECT_EQ(total, 4);
    });
    ASSERT_TRUE(one.ok()) << one.status().message();
    ASSERT_TRUE(two.ok()) << two.status().message();
    EXPECT_EQ(calls, 4);
    EXPECT_EQ(last, 4);
    ASSERT_EQ(one->uavs.size(), 12u);  // 4 episodes x 3 UAVs
    ASSERT_EQ(two->uavs.size(), 12u);
    for (std::size_t i = 0; i < one->uavs.size(); ++i) {
      EXPECT_EQ(one->uavs[i].path_length, two->uavs[i].path_length) << i;
      EXPECT_EQ(one->uavs[i].outcome, two->uavs[i].outcome) << i;
    }
    EXPECT_EQ(one->summary.spl, two->summary.spl);
    EXPECT_GT(one->uavs[0].straight_line, 0);
  }
}

// A suite evaluates two names of one world once: the key is the env and the realism, so that
// a realism column is not taken for its lockstep twin.
TEST(EvaluateTest, ScenariosOfOneWorldShareAKeyAndRealismMakesAnotherWorld) {
  const auto key = [](const std::string& scenario) {
    auto cfg = ScenarioConfig(Small(), scenario);
    EXPECT_TRUE(cfg.ok()) << scenario;
    return cfg.ok() ? ScenarioWorldKey(*cfg) : std::string();
  };
  EXPECT_EQ(key("forest/cylinder:4"), key("forest/cylinder:4"));
  EXPECT_EQ(key("forest/uavs:8"), key("forest/uavs:8/lockstep"));
  EXPECT_NE(key("forest/uavs:8/lockstep"), key("forest/uavs:8/realism:airsim_ros"));
  EXPECT_NE(key("forest/uavs:8/realism:airsim_ros"), key("forest/uavs:8/realism:d435_depth"));
  EXPECT_NE(key("forest/circle/uavs:8"), key("forest/disc/uavs:8"));
}

TEST(EvaluateTest, AStochasticEvaluationSamplesActions) {
  const config::Config c = Small();
  auto mean = EvaluateScenario(Request(c, 1, false));
  auto sampled = EvaluateScenario(Request(c, 1, true));
  ASSERT_TRUE(mean.ok()) << mean.status().message();
  ASSERT_TRUE(sampled.ok()) << sampled.status().message();
  int differ = 0;
  for (std::size_t i = 0; i < mean->uavs.size(); ++i)
    differ += mean->uavs[i].path_length != sampled->uavs[i].path_length;
  EXPECT_GT(differ, 6) << "of 12 UAV-episodes, sampled actions took as many paths as the mean action";
}

TEST(EvaluateTest, RecordsTrajectoriesOfTheFirstEpisodes) {
  EvalRequest r = Request(Small(), 2);
  r.record_episodes = 2;
  auto result = EvaluateScenario(r);
  ASSERT_TRUE(result.ok()) << result.status().message();
  ASSERT_EQ(result->trajectories.size(), 2u);
  const Trajectory& t = result->trajectories[0];
  EXPECT_EQ(t.episode, 0);
  ASSERT_EQ(t.paths.size(), 3u);
  EXPECT_EQ(t.starts.size(), 3u);
  EXPECT_EQ(t.obstacles.size(), 2u);  // the scenario's two cubes
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_GE(t.paths[i].size(), 2u);
    EXPECT_LT((t.paths[i].front() - t.starts[i]).norm(), 1e-3) << "a path starts at its UAV's start";
  }
}

double Number(const google::protobuf::Struct& s, const std::string& key) {
  const auto it = s.fields().find(key);
  return it == s.fields().end() ? std::nan("") : it->second.number_value();
}

// episodes.jsonl holds every UAV-episode, and the aggregates of results.json follow from it
// exactly, recomputed here from the paper's formulas (not through Summarise).
TEST(EvaluateTest, EpisodesJsonlRecomputesEveryAggregateExactly) {
  EvalRequest r = Request(Small(), 2);
  r.scenario = "forest/cube:2/on_path";
  r.config.mutable_env()->set_max_episode_steps(40);
  auto result = EvaluateScenario(r);
  ASSERT_TRUE(result.ok()) << result.status().message();
  PolicyResults policy;
  policy.label = "P";
  policy.by_scenario[r.scenario] = *result;
  const fs::path dir = fs::temp_directory_path() / ("cfsnav_episodes_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ASSERT_TRUE(WriteEpisodesJsonl((dir / "episodes.jsonl").string(), {policy}).ok());
  ASSERT_TRUE(WriteResultsJson((dir / "results.json").string(), {policy}).ok());

  std::ifstream in(dir / "episodes.jsonl");
  int lines = 0, arrived = 0;
  double spl = 0, extra = 0, extra_sq = 0;
  std::map<double, std::pair<double, int>> speed_by_episode;
  std::map<std::string, int> outcomes;
  for (std::string line; std::getline(in, line); ++lines) {
    google::protobuf::Struct e;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(line, &e).ok()) << line;
    const std::string outcome = e.fields().at("outcome").string_value();
    const double p = Number(e, "path_length"), l = Number(e, "straight_line"), t = Number(e, "flight_time");
    ++outcomes[outcome];
    if (outcome == "arrived") {
      ++arrived;
      spl += l / std::max(p, l);
      extra += p - l;
      extra_sq += (p - l) * (p - l);
    }
    auto& [sum, count] = speed_by_episode[Number(e, "episode")];
    sum += t > 0 ? p / t : 0.0;
    ++count;
    EXPECT_EQ(e.fields().at("positions").list_value().values_size() > 0, true);
    EXPECT_EQ(e.fields().at("start").list_value().values_size(), 3);
  }
  ASSERT_EQ(lines, 12);  // 4 episodes x 3 UAVs

  google::protobuf::Struct results;
  std::ifstream json_in(dir / "results.json");
  const std::string json((std::istreambuf_iterator<char>(json_in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &results).ok());
  const google::protobuf::Struct& row = results.fields()
                                            .at("policies")
                                            .list_value()
                                            .values(0)
                                            .struct_value()
                                            .fields()
                                            .at("scenarios")
                                            .list_value()
                                            .values(0)
                                            .struct_value();
  EXPECT_EQ(Number(row, "uav_episodes"), 12);
  EXPECT_EQ(Number(row, "success_rate"), arrived / 12.0);
  EXPECT_EQ(Number(row, "spl"), spl / 12.0);
  for (const char* failure :
       {"uav_collision", "obstacle_collision", "scenery_collision", "ground_contact", "left_volume", "timeout"}) {
    EXPECT_EQ(Number(row, std::string(failure) + "_rate"), outcomes[failure] / 12.0) << failure;
  }
  if (arrived > 0) {
    EXPECT_DOUBLE_EQ(Number(row, "extra_distance_mean"), extra / arrived);
  }
  double speed_sum = 0;
  for (const auto& [episode, sum_count] : speed_by_episode) speed_sum += sum_count.first / sum_count.second;
  EXPECT_EQ(Number(row, "episodes"), 4);
  EXPECT_DOUBLE_EQ(Number(row, "speed_mean"), speed_sum / 4.0);
  fs::remove_all(dir);
}

TEST(EvaluateTest, BadRequestsAreClearErrors) {
  EvalRequest r = Request(Small(), 1);
  r.fingerprint ^= 1;
  auto wrong = EvaluateScenario(r);
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(wrong.status().message().find("does not match the config's network"), std::string::npos);
  r = Request(Small(), 1);
  r.scenario = "moon";
  EXPECT_EQ(EvaluateScenario(r).status().code(), StatusCode::kInvalidArgument);
  r = Request(Small(), 1);
  r.episodes = 0;
  EXPECT_EQ(EvaluateScenario(r).status().code(), StatusCode::kInvalidArgument);
}

class CheckpointPolicyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cfsnav_eval_ckpt_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CheckpointPolicyTest, ARunDirectoryGivesItsNewestValidCheckpointsPolicyAndConfig) {
  const config::Config c = Small();
  const EvalRequest r = Request(c, 1);
  checkpoint::CheckpointStore store(dir_.string(), 3);
  checkpoint::Payload p;
  p.set_updates(40);
  p.set_config_text(EffectiveConfigText(c));
  p.set_architecture_fingerprint(r.fingerprint);
  p.mutable_policy()->Assign(r.policy.begin(), r.policy.end());
  ASSERT_TRUE(store.Write(p).ok());
  auto loaded = checkpoint::LoadCheckpointPolicy(dir_.string());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->updates, 40);
  EXPECT_EQ(loaded->fingerprint, r.fingerprint);
  EXPECT_EQ(loaded->policy, r.policy);
  EXPECT_EQ(loaded->config.env().num_uavs(), 3);
  EXPECT_NE(loaded->source.find("ckpt-000000000040.pb"), std::string::npos);
  // The file itself, then the same file corrupt.
  auto file = checkpoint::LoadCheckpointPolicy(loaded->source);
  ASSERT_TRUE(file.ok()) << file.status().message();
  std::ofstream(loaded->source, std::ios::binary | std::ios::trunc) << "garbage";
  auto corrupt = checkpoint::LoadCheckpointPolicy(loaded->source);
  EXPECT_EQ(corrupt.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(corrupt.status().message().find(loaded->source), std::string::npos) << corrupt.status().message();
  EXPECT_EQ(checkpoint::LoadCheckpointPolicy(dir_.string()).status().code(),
            StatusCode::kNotFound);  // nothing valid left
}

TEST_F(CheckpointPolicyTest, MissingPathsAndCheckpointsWithoutAPolicyAreRefused) {
  EXPECT_EQ(checkpoint::LoadCheckpointPolicy((dir_ / "nothing").string()).status().code(), StatusCode::kNotFound);
  checkpoint::CheckpointStore store(dir_.string(), 3);
  checkpoint::Payload p;
  p.set_updates(1);
  ASSERT_TRUE(store.Write(p).ok());
  auto loaded = checkpoint::LoadCheckpointPolicy(dir_.string());
  EXPECT_EQ(loaded.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(loaded.status().message().find("holds no policy"), std::string::npos);
}

TEST(ReportTest, PaperCellsTablesAndFiles) {
  env::MetricsSummary m;
  m.uavs = 10;
  m.success_rate = 0.95;
  m.spl = 0.901;
  m.extra_distance_mean = 0.42;
  m.extra_distance_std = 0.31;
  m.speed_mean = 1.21;
  m.speed_std = 0.1;
  EXPECT_EQ(PaperCells(m), "| 95.0 | 90.1 | 0.42 ± 0.31 | 1.21 ± 0.10 |");
  env::MetricsSummary none;
  EXPECT_EQ(PaperCells(none), "| 0.0 | 0.0 | - | - |");
  EvalSuite suite;
  auto* table = suite.add_table();
  table->set_title("Table I");
  auto* col = table->add_column();
  col->set_label("Forest");
  col->set_scenario("forest");
  std::vector<PolicyResults> policies(2);
  policies[0].label = "SAC+RAE";
  policies[0].by_scenario["forest"].summary = none;
  policies[1].label = "CFS";
  policies[1].by_scenario["forest"].summary = m;
  const std::string md = MarkdownTables(suite, policies);
  EXPECT_NE(md.find("### Table I"), std::string::npos);
  EXPECT_NE(md.find("| Forest | CFS | 95.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Forest | delta (CFS - SAC+RAE) | +95.0 | +90.1 |"), std::string::npos) << md;
  const fs::path json = fs::temp_directory_path() / ("cfsnav_report_" + std::to_string(::getpid()) + ".json");
  const fs::path csv = fs::temp_directory_path() / ("cfsnav_report_" + std::to_string(::getpid()) + ".csv");
  ASSERT_TRUE(WriteResultsJson(json.string(), policies).ok());
  ASSERT_TRUE(WriteResultsCsv(csv.string(), policies).ok());
  std::ifstream in(csv);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(first.rfind("SAC+RAE,,0,mean,forest,0,0,0,", 0), 0u) << first;
  fs::remove(json);
  fs::remove(csv);
}

}  // namespace
}  // namespace cfsnav::actor::eval
