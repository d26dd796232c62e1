// How a UAV's episode ends: the one list of outcomes and their names. The simulator counts them
// (actor/env/episode_metrics.h), the actors report the rates of the endings on the wire
// (common/dds/messages.h, idl/actor_status.idl), the learner writes them into the metrics line
// as "<name>_rate" (EndingRateKey), evaluation reports name them (actor/eval/report.h), and the
// dashboard draws them from the list the server puts into its page (learner/http). Adding an
// outcome here adds it everywhere but on the wire, whose IDL field list
// (common/dds/topic_codecs.h) the compiler then asks for. Pure; thread-safe.
#pragma once

#include <array>
#include <string>

#include "common/util/status.h"

namespace cfsnav::metrics {

enum class Outcome {
  kRunning,  // not ended yet
  kArrived,
  kUavCollision,
  kObstacleCollision,
  kSceneryCollision,
  kGroundContact,
  kLeftVolume,
  kTimeout,
};
inline constexpr int kOutcomes = 8;

// The endings that are not an arrival, in the order every report, file and the wire list them.
inline constexpr std::array<Outcome, 6> kEndings = {Outcome::kUavCollision,     Outcome::kObstacleCollision,
                                                    Outcome::kSceneryCollision, Outcome::kGroundContact,
                                                    Outcome::kLeftVolume,       Outcome::kTimeout};
inline constexpr int kEndingCount = static_cast<int>(kEndings.size());

// "running", "arrived", "uav_collision", "obstacle_collision", "scenery_collision",
// "ground_contact", "left_volume", "timeout".
const char* OutcomeName(Outcome outcome);
// As people read it in a table's header or a legend: "UAV collision", ..., "time-out".
const char* OutcomeLabel(Outcome outcome);
// InvalidArgument naming the value and the names it may take.
Expected<Outcome> ParseOutcome(const std::string& name);
// A UAV, obstacle or scenery collision (the three the paper counts as collisions).
bool IsCollision(Outcome outcome);
// The name of its rate in the metrics line, results.json and results.csv: "uav_collision_rate".
std::string EndingRateKey(Outcome outcome);

}  // namespace cfsnav::metrics
