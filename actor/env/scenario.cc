#include "actor/env/scenario.h"

#include <charconv>
#include <sstream>
#include <vector>

namespace cfsnav::actor::env {
namespace {

Expected<int> Count(const std::string& name, const std::string& part, const std::string& digits) {
  int n = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc() || end != digits.data() + digits.size() || n < 0) {
    return InvalidArgument("scenario \"" + name + "\": \"" + part + "\" needs a count, e.g. cylinder:4");
  }
  return n;
}

}  // namespace

Status ApplyScenario(const std::string& name, config::EnvConfig* env) {
  std::vector<std::string> parts;
  std::stringstream in(name);
  for (std::string part; std::getline(in, part, '/');) parts.push_back(part);
  if (parts.empty() || parts[0].empty()) return InvalidArgument("scenario \"" + name + "\": empty");
  config::EnvConfig::Scene scene;
  std::string scene_name = parts[0];
  for (char& c : scene_name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (!config::EnvConfig::Scene_Parse(scene_name, &scene)) {
    return InvalidArgument("scenario \"" + name + "\": unknown scene \"" + parts[0] +
                           "\" (playground, grassland, snow_mountain, forest)");
  }
  config::EnvConfig out = *env;
  out.set_scene(scene);
  // A scenario is a test distribution: the head-on pairs are a training curriculum and do not
  // carry into it, so that every policy of a comparison meets the same episodes.
  out.clear_head_on_pair_fraction();
  out.clear_head_on_pairs_level();
  bool obstacles_given = false, on_path = false;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (part == "random" || part == "circle") {
      out.set_initialisation(part == "circle" ? config::EnvConfig::CIRCLE : config::EnvConfig::RANDOM);
      continue;
    }
    if (part == "on_path") {
      on_path = true;
      continue;
    }
    if (part == "head_on") {
      out.set_head_on_pair_fraction(1);
      continue;
    }
    const auto colon = part.find(':');
    if (colon == std::string::npos) {
      return InvalidArgument("scenario \"" + name + "\": unknown part \"" + part +
                             "\" (SHAPE:COUNT, on_path, head_on, random, circle or uavs:N)");
    }
    const std::string key = part.substr(0, colon);
    CFSNAV_ASSIGN_OR_RETURN(const int n, Count(name, part, part.substr(colon + 1)));
    if (key == "uavs") {
      out.set_num_uavs(n);
      continue;
    }
    std::string shape_name = key;
    for (char& c : shape_name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    config::ObstacleSpec::Shape shape;
    if (!config::ObstacleSpec::Shape_Parse(shape_name, &shape)) {
      return InvalidArgument("scenario \"" + name + "\": unknown obstacle shape \"" + key +
                             "\" (cube, sphere, triangle, cylinder, uav)");
    }
    if (!obstacles_given) out.clear_obstacles();
    obstacles_given = true;
    auto* o = out.add_obstacles();
    o->set_shape(shape);
    o->set_count(n);
  }
  for (auto& o : *out.mutable_obstacles()) {
    if (!on_path) break;
    o.set_placement(config::ObstacleSpec::ON_PATH);
    // In the way, an obstacle is 1-2 m across unless the config sized it (the scenario's own
    // obstacles come with the proto's defaults).
    if (obstacles_given) {
      o.set_min_size(1.0f);
      o.set_max_size(2.0f);
    }
  }
  *env = out;
  return Status::Ok();
}

}  // namespace cfsnav::actor::env
