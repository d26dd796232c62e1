# learner/: replay, the SAC+RAE+CFS update, checkpoints, dashboard, cfsnav-learner.
cfsnav_add_scalar_library(NAME cfsnav_sac
  SOURCES
    sac/q_network.cc
    sac/critic.cc
    sac/decoder.cc
    sac/sac_agent.cc
  LIBS cfsnav_policy)

add_library(cfsnav_replay STATIC
  replay/rate_limiter.cc
  replay/replay_buffer.cc)
target_link_libraries(cfsnav_replay PUBLIC cfsnav_util cfsnav_sac)

add_library(cfsnav_checkpoint STATIC
  checkpoint/checkpoint_store.cc)
target_link_libraries(cfsnav_checkpoint PUBLIC cfsnav_util cfsnav_proto)

add_library(cfsnav_ingest STATIC ingest/ingest.cc)
target_link_libraries(cfsnav_ingest PUBLIC cfsnav_replay cfsnav_dds)

add_library(cfsnav_learner STATIC learner.cc)
target_link_libraries(cfsnav_learner PUBLIC cfsnav_ingest cfsnav_checkpoint cfsnav_sac)
add_executable(cfsnav-learner cfsnav_learner_main.cc)
target_link_libraries(cfsnav-learner PRIVATE cfsnav_learner cfsnav_config)
