// Fuzzes what the learner does with actor statuses from the network: the wire struct as
// Cyclone hands it over (tests/fuzz/actor_status_input.h), StatusTopic::FromWire, then
// Telemetry::OnActorStatus (dds::CheckActorStatus first) for up to 64 of them, as
// Learner::PollStatuses does, with a table of at most 4 actors.
// Properties: no crash, leak or hang; /api/status (StatusJson) parses as JSON whatever came;
// the table never holds more than max_actors; every status kept passed CheckActorStatus.
#include <cstdlib>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include "common/dds/wire.h"
#include "learner/telemetry.h"
#include "tests/fuzz/actor_status_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  cfsnav::learner::Telemetry telemetry({.max_actors = 4, .learner_incarnation = 0x1234});
  for (const cfsnav::dds::ActorStatusMsg& s : cfsnav::fuzz::ActorStatusesFromBytes(data, size)) {
    (void)telemetry.OnActorStatus(s);
  }
  const auto actors = telemetry.Actors();
  if (actors.size() > 4) std::abort();
  for (const auto& [id, s] : actors) {
    if (!cfsnav::dds::CheckActorStatus(s).ok()) std::abort();
  }
  google::protobuf::Struct parsed;
  if (!google::protobuf::util::JsonStringToMessage(telemetry.StatusJson(), &parsed).ok()) std::abort();
  return 0;
}
