// cfsnav-actor: one swarm simulator publishing experience to the learner and acting with the
// newest policy it broadcasts (actor/actor_loop.h). SIGTERM or SIGINT: flush and exit 0.
//   build/bin/cfsnav-actor --config C --actor-id K [--max-steps N]
//   build/bin/cfsnav-actor --config C --actor-id-from-host   (replicas of one container spec)
#include <unistd.h>

#include <functional>
#include <string>

#include <spdlog/spdlog.h>

#include "actor/actor_loop.h"
#include "common/config/config_cli.h"
#include "common/util/stop_signal.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  FlagParser flags("cfsnav-actor", "Simulate a UAV swarm and publish its experience over DDS.");
  CommonFlags common;
  AddCommonFlags(&flags, &common);
  int64_t actor_id = 0, max_steps = 0;
  bool from_host = false;
  flags.AddInt("actor-id", &actor_id, {0, 65535}, "this actor's id K (seeds with seed + K); default 0");
  flags.AddBool("actor-id-from-host", &from_host,
                "derive the id from the host name (a hash, in [0, 65535]): scaled containers, one name each");
  flags.AddInt("max-steps", &max_steps, {}, "stop after this many swarm steps (0: until signalled)");
  const auto resolve_id = [&] {
    if (!from_host) return;
    char host[256] = {};
    ::gethostname(host, sizeof(host) - 1);
    actor_id = static_cast<int64_t>(std::hash<std::string>{}(host) % 65536);
  };
  MainSpec spec{"actor", &flags, &common,
                [&]() -> std::optional<int> {
                  resolve_id();
                  return static_cast<int>(actor_id);
                },
                [&](const config::Config& cfg) -> Status {
                  const std::atomic<bool>& stop = InstallStopSignal();
                  nn::SetThreads(cfg.actor().num_threads());
                  CFSNAV_ASSIGN_OR_RETURN(auto loop, actor::ActorLoop::Create(cfg, static_cast<int>(actor_id)));
                  spdlog::info("actor {} running ({} UAVs, domain {}{})", actor_id, cfg.env().num_uavs(),
                               cfg.transport().domain_id(),
                               cfg.transport().security().enabled() ? ", DDS Security on" : "");
                  CFSNAV_RETURN_IF_ERROR(loop->Run(stop, max_steps));
                  spdlog::info("actor {} done: {} swarm steps, policy version {}", actor_id, loop->swarm_steps(),
                               loop->policy_version());
                  return Status::Ok();
                }};
  return RunMain(spec, argc, argv);
}
