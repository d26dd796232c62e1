#include "learner/metrics_line.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/dds/wire.h"
#include "common/metrics/episode_outcome.h"
#include "common/metrics/training_keys.h"

namespace cfsnav::learner {
namespace {

namespace key = metrics::training;

dds::ActorStatusMsg Actor(uint32_t id, double success, double timeout_rate) {
  dds::ActorStatusMsg s;
  s.actor_id = id;
  s.success_rate = success;
  s.ending_rate.back() = timeout_rate;  // the time-out
  s.env_steps = 100 * id;
  s.seconds.camera = 1.5;
  return s;
}

TEST(MetricsLineTest, TheActorsAreAveragedTheRefusalsSummedAndEveryValueNamedByItsKey) {
  sac::UpdateMetrics m;
  m.update = 41;
  m.critic_loss = std::nan("");  // written as null, read back as NaN
  m.cfs_masks.push_back({.name = "latent", .zero_fraction = 0.25});
  ingest::IngestCounters in;
  in.steps = 640;
  in.refused[static_cast<int>(dds::Rejection::kShape)] = 3;
  in.refused[static_cast<int>(dds::Rejection::kNonFinite)] = 1;
  in.steps_by_actor[1] = 640;
  TrainerTotals t;
  t.updates = 42;
  t.env_steps = 9640;
  t.live_actors = 2;
  t.trainer_seconds = {{"wait", 2.5}};
  t.validation = metrics::ValidationResult{.update = 40, .success_rate = 0.9};
  const MetricsLine line = MakeMetricsLine(m, in, {{1, Actor(1, 0.5, 0.25)}, {2, Actor(2, 1.0, 0.75)}}, t);
  const metrics::MetricsRecord& r = line.record;
  EXPECT_EQ(r.Get(key::kUpdate), 42);
  EXPECT_EQ(r.Get(key::kEnvSteps), 9640);
  EXPECT_TRUE(std::isnan(*r.Get(key::kCriticLoss)));
  EXPECT_EQ(r.Get(key::kSuccessRate), 0.75);
  EXPECT_EQ(r.Get(metrics::EndingRateKey(metrics::Outcome::kTimeout)), 0.5);
  EXPECT_EQ(r.Get(metrics::EndingRateKey(metrics::Outcome::kUavCollision)), 0);
  EXPECT_EQ(r.Get(key::kRefused), 4);
  EXPECT_EQ(r.Get(key::RefusedKey(dds::RejectionName(dds::Rejection::kShape))), 3);
  EXPECT_EQ(r.Get(key::TrainerSecondsKey("wait")), 2.5);
  EXPECT_EQ(r.Get(key::MaskKey(key::MaskStat::kZeroFraction, "latent")), 0.25);
  EXPECT_EQ(r.Get(key::kValidationSuccessRate), 0.9);
  EXPECT_FALSE(r.Get(key::kReplayPersisted).has_value());  // no persist committed yet
  EXPECT_EQ(r.GetActor(1, key::kActorIngestedSteps), 640);
  EXPECT_EQ(r.GetActor(2, key::kActorIngestedSteps), 0);
  EXPECT_EQ(r.GetActor(2, key::kActorEnvSteps), 200);
  EXPECT_EQ(r.GetActor(2, key::ActorSecondsKey("camera")), 1.5);
  EXPECT_EQ(line.values.update, 42);
  EXPECT_EQ(line.values.success_rate, 0.75);
  ASSERT_EQ(line.values.cfs_zero_fraction.size(), 1u);
  // Every name the line holds is one the keys list.
  const std::vector<std::string> keys = key::LineKeys();
  for (const auto& [name, value] : r.values()) EXPECT_TRUE(key::IsListed(name, keys)) << name;
}

}  // namespace
}  // namespace cfsnav::learner
