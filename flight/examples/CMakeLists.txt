# The policy library's example, as a project of its own against an installed cfsnav_policy:
#   cmake -S <prefix>/share/cfsnav_policy/example -B build -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(cfsnav_policy_example C)
find_package(cfsnav_policy 0.1 REQUIRED)
add_executable(cfsnav-replay-episode replay_episode.c)
target_link_libraries(cfsnav-replay-episode PRIVATE cfsnav::policy m)
