#include "actor/env/scenario.h"

#include "common/config/config_loader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <sstream>
#include <vector>

namespace cfsnav::actor::env {
namespace {

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

Expected<int> Count(const std::string& name, const std::string& part, const std::string& digits) {
  int n = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc() || end != digits.data() + digits.size() || n < 0) {
    return InvalidArgument("scenario \"" + name + "\": \"" + part + "\" needs a count, e.g. cylinder:4");
  }
  return n;
}

}  // namespace

Expected<std::string> RealismProfilePath(const std::string& name) {
  const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!plain) return InvalidArgument("realism profile \"" + name + "\": a name of letters, digits, _ and -");
  return "configs/realism/" + name + ".pbtxt";
}

Status ApplyScenario(const std::string& name, config::Config* config) {
  std::vector<std::string> parts;
  std::stringstream in(name);
  for (std::string part; std::getline(in, part, '/');) parts.push_back(part);
  if (parts.empty() || parts[0].empty()) return InvalidArgument("scenario \"" + name + "\": empty");
  config::EnvConfig::Scene scene;
  if (!config::EnvConfig::Scene_Parse(Upper(parts[0]), &scene)) {
    return InvalidArgument("scenario \"" + name + "\": unknown scene \"" + parts[0] +
                           "\" (playground, grassland, snow_mountain, forest)");
  }
  config::Config whole = *config;
  config::EnvConfig& out = *whole.mutable_env();
  out.set_scene(scene);
  // A scenario is a test distribution: the head-on pairs are a training curriculum and do not
  // carry into it, so that every policy of a comparison meets the same episodes.
  out.clear_head_on_pair_fraction();
  out.clear_head_on_pairs_level();
  bool obstacles_given = false, on_path = false;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (config::EnvConfig::Initialisation init; config::EnvConfig::Initialisation_Parse(Upper(part), &init)) {
      out.set_initialisation(init);
      continue;
    }
    if (part == "lockstep") {
      whole.clear_realism();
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
                             "\" (SHAPE:COUNT, on_path, head_on, random, circle, circle_jitter, disc, uavs:N, "
                             "realism:NAME or lockstep)");
    }
    const std::string key = part.substr(0, colon);
    if (key == "realism") {
      CFSNAV_ASSIGN_OR_RETURN(const std::string path, RealismProfilePath(part.substr(colon + 1)));
      CFSNAV_RETURN_IF_ERROR(
          LoadTextProtoFile(path, "realism profile", whole.mutable_realism()).WithContext("scenario \"" + name + "\""));
      continue;
    }
    CFSNAV_ASSIGN_OR_RETURN(const int n, Count(name, part, part.substr(colon + 1)));
    if (key == "uavs") {
      out.set_num_uavs(n);
      continue;
    }
    config::ObstacleSpec::Shape shape;
    if (!config::ObstacleSpec::Shape_Parse(Upper(key), &shape)) {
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
  *config = whole;
  return Status::Ok();
}

}  // namespace cfsnav::actor::env
