#include "common/metrics/episode_outcome.h"

namespace cfsnav::metrics {
namespace {

struct Named {
  const char* name;
  const char* label;
};
constexpr Named kNamed[kOutcomes] = {{"running", "running"},
                                     {"arrived", "arrived"},
                                     {"uav_collision", "UAV collision"},
                                     {"obstacle_collision", "obstacle collision"},
                                     {"scenery_collision", "scenery collision"},
                                     {"ground_contact", "ground contact"},
                                     {"left_volume", "left the volume"},
                                     {"timeout", "time-out"}};

}  // namespace

const char* OutcomeName(Outcome outcome) { return kNamed[static_cast<int>(outcome)].name; }
const char* OutcomeLabel(Outcome outcome) { return kNamed[static_cast<int>(outcome)].label; }

Expected<Outcome> ParseOutcome(const std::string& name) {
  std::string names;
  for (int k = 0; k < kOutcomes; ++k) {
    if (name == kNamed[k].name) return static_cast<Outcome>(k);
    names += std::string(k ? ", " : "") + kNamed[k].name;
  }
  return InvalidArgument("outcome \"" + name + "\": not one of " + names);
}

bool IsCollision(Outcome o) {
  return o == Outcome::kUavCollision || o == Outcome::kObstacleCollision || o == Outcome::kSceneryCollision;
}

std::string EndingRateKey(Outcome outcome) { return std::string(OutcomeName(outcome)) + "_rate"; }

}  // namespace cfsnav::metrics
