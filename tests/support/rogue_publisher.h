// What the learner's integration test and the chaos soak share: a DDS connection as a given
// identity of a test's config, and a rogue publisher that sends every kind of bad transition
// batch into the learner's topic (NaN, an action out of bounds, a short frame, a wrong image
// size, a wrong schema, more steps than any actor sends, a finite reward no step can earn).
// Header-only; for tests only.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/config/config_loader.h"
#include "common/config/config_override.h"
#include "common/dds/topics.h"
#include "common/util/stop_signal.h"
#include "tests/support/processes.h"

namespace cfsnav::testing {

// The actor id the rogue publishes as (in its partition, so that the learner reads its batches).
inline constexpr uint32_t kRogueActor = 77;

// A child process's connection: the test's config with `overrides`, as `identity`.
inline Expected<std::unique_ptr<dds::Connection>> ConnectAs(const std::filesystem::path& config_path,
                                                            const std::vector<std::string>& overrides,
                                                            const std::string& identity) {
  CFSNAV_ASSIGN_OR_RETURN(config::Config cfg, LoadConfigFile(config_path.string()));
  CFSNAV_RETURN_IF_ERROR(ApplyOverrides(overrides, &cfg));
  return dds::Connection::Open(cfg.transport(), identity);
}

// The rogue publisher, in a child process: rounds of each kind of bad batch, every 50 ms, from
// when the learner's reader is there until SIGTERM. (Counts are not exact: a volatile reader
// misses what a writer sends before both sides have discovered each other.) After its first
// round it writes a byte to `published_fd` (when >= 0) and closes it. Returns the child's exit
// code: 0 when stopped, 11-14 when it could not connect, create its writer, match the learner
// within 60 s, or write.
inline int PublishRogueBatches(const std::filesystem::path& config_path, int side, int most_steps,
                               int published_fd = -1) {
  auto connection = ConnectAs(config_path, {}, "rogue");
  if (!connection.ok()) return std::fprintf(stderr, "%s\n", connection.status().message().c_str()), 11;
  auto out = dds::Publisher<dds::TransitionBatchMsg>::Create(connection->get(), kRogueActor);
  if (!out.ok()) return 12;
  if (!WaitFor(
          [&] {
            auto m = (*out)->Matched();
            return m.ok() && *m > 0;
          },
          std::chrono::seconds(60)))
    return 13;
  const std::vector<uint8_t> frame(side * side, 100), short_frame(side * side - 1, 100);
  dds::UavStepMsg good;
  good.next_frame = frame;
  good.action = {0.1f, 0.2f, 0.3f};
  std::vector<std::vector<dds::UavStepMsg>> storage;  // what the batches' step spans point to
  storage.reserve(7);
  std::vector<dds::TransitionBatchMsg> rogue;
  const auto add = [&](int steps,
                       const std::function<void(dds::TransitionBatchMsg&, std::vector<dds::UavStepMsg>&)>& spoil) {
    std::vector<dds::UavStepMsg>& s = storage.emplace_back(steps, good);
    dds::TransitionBatchMsg b;
    b.actor_id = kRogueActor;
    b.height = b.width = side;
    spoil(b, s);
    b.steps = s;
    rogue.push_back(b);
  };
  add(2, [](auto&, auto& s) { s[1].reward = std::nanf(""); });
  add(2, [](auto&, auto& s) { s[0].action[1] = -3.0f; });
  add(2, [&](auto&, auto& s) { s[0].next_frame = short_frame; });
  add(2, [side](auto& b, auto&) { b.width = side + 1; });
  add(2, [](auto& b, auto&) { b.schema_version = 99; });
  add(most_steps + 1, [](auto&, auto&) {});             // more steps than any actor sends
  add(2, [](auto&, auto& s) { s[1].reward = 1e30f; });  // finite, beyond obs::TransitionBounds
  const std::atomic<bool>& stop = InstallStopSignal();
  for (uint64_t seq = 0; !stop;) {
    for (dds::TransitionBatchMsg& b : rogue) {
      b.seq = seq++;
      if (!(*out)->Write(b).ok()) return 14;
    }
    if (published_fd >= 0) {
      const char published = 1;
      (void)!::write(published_fd, &published, 1);
      ::close(published_fd);
      published_fd = -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

}  // namespace cfsnav::testing
