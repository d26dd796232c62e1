#include "common/config/config_validate.h"

#include <cmath>
#include <optional>
#include <sstream>

#include <google/protobuf/text_format.h>

#include "common/util/logging.h"
#include "options.pb.h"

namespace cfsnav {
namespace {

namespace pb = google::protobuf;

std::string Num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string ValueText(const pb::Message& msg, const pb::FieldDescriptor* field) {
  std::string out;
  pb::TextFormat::PrintFieldValueToString(msg, field, -1, &out);
  return out;
}

std::optional<double> NumericValue(const pb::Message& msg, const pb::FieldDescriptor* field) {
  const pb::Reflection* r = msg.GetReflection();
  switch (field->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return r->GetInt32(msg, field);
    case pb::FieldDescriptor::CPPTYPE_INT64:
      return static_cast<double>(r->GetInt64(msg, field));
    case pb::FieldDescriptor::CPPTYPE_UINT32:
      return r->GetUInt32(msg, field);
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      return static_cast<double>(r->GetUInt64(msg, field));
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return r->GetFloat(msg, field);
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      return r->GetDouble(msg, field);
    default:
      return std::nullopt;
  }
}

// "must be in [1, 64]", "must be > 0", ... for the bounds declared on the field.
std::string RangeText(const pb::FieldOptions& o) {
  const bool lo = o.HasExtension(config::min) || o.HasExtension(config::gt);
  const bool hi = o.HasExtension(config::max) || o.HasExtension(config::lt);
  const bool lo_open = o.HasExtension(config::gt);
  const bool hi_open = o.HasExtension(config::lt);
  const double lo_v = lo_open ? o.GetExtension(config::gt) : o.GetExtension(config::min);
  const double hi_v = hi_open ? o.GetExtension(config::lt) : o.GetExtension(config::max);
  if (lo && hi) {
    return std::string("must be in ") + (lo_open ? "(" : "[") + Num(lo_v) + ", " + Num(hi_v) + (hi_open ? ")" : "]");
  }
  if (lo) return std::string("must be ") + (lo_open ? "> " : ">= ") + Num(lo_v);
  return std::string("must be ") + (hi_open ? "< " : "<= ") + Num(hi_v);
}

Status CheckField(const pb::Message& msg, const pb::FieldDescriptor* field, const std::string& path) {
  const auto value = NumericValue(msg, field);
  if (!value) return Status::Ok();
  const auto bad = [&](const std::string& why) {
    return InvalidArgument(path + " = " + ValueText(msg, field) + ": " + why);
  };
  if (!std::isfinite(*value)) return bad("must be finite");
  const pb::FieldOptions& o = field->options();
  const bool ok = (!o.HasExtension(config::min) || *value >= o.GetExtension(config::min)) &&
                  (!o.HasExtension(config::max) || *value <= o.GetExtension(config::max)) &&
                  (!o.HasExtension(config::gt) || *value > o.GetExtension(config::gt)) &&
                  (!o.HasExtension(config::lt) || *value < o.GetExtension(config::lt));
  return ok ? Status::Ok() : bad(RangeText(o));
}

// Walks every field, set or defaulted, of msg and its sub-messages.
Status CheckRanges(const pb::Message& msg, const std::string& prefix) {
  const pb::Descriptor* type = msg.GetDescriptor();
  const pb::Reflection* refl = msg.GetReflection();
  for (int i = 0; i < type->field_count(); ++i) {
    const pb::FieldDescriptor* field = type->field(i);
    const std::string path = prefix.empty() ? field->name() : prefix + "." + field->name();
    if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (field->is_repeated()) {
        for (int k = 0; k < refl->FieldSize(msg, field); ++k) {
          CFSNAV_RETURN_IF_ERROR(
              CheckRanges(refl->GetRepeatedMessage(msg, field, k), path + "[" + std::to_string(k) + "]"));
        }
      } else {
        CFSNAV_RETURN_IF_ERROR(CheckRanges(refl->GetMessage(msg, field), path));
      }
    } else if (!field->is_repeated()) {
      CFSNAV_RETURN_IF_ERROR(CheckField(msg, field, path));
    }
  }
  return Status::Ok();
}

Status Below(const std::string& a, double va, const std::string& b, double vb) {
  if (va < vb) return Status::Ok();
  return InvalidArgument(a + " = " + Num(va) + ": must be < " + b + " (" + Num(vb) + ")");
}

Status CheckEnv(const config::Config& c) {
  const auto& env = c.env();
  for (int k = 0; k < env.obstacles_size(); ++k) {
    const auto& o = env.obstacles(k);
    const std::string p = "env.obstacles[" + std::to_string(k) + "].";
    if (o.min_size() > o.max_size()) {
      return InvalidArgument(p + "min_size = " + Num(o.min_size()) + ": must be <= " + p + "max_size (" +
                             Num(o.max_size()) + ")");
    }
    if (o.min_height() > o.max_height()) {
      return InvalidArgument(p + "min_height = " + Num(o.min_height()) + ": must be <= " + p + "max_height (" +
                             Num(o.max_height()) + ")");
    }
  }
  const double half_span = 0.5 * std::min(env.arena_x(), env.arena_y());
  if (env.circle_radius() + c.uav().collision_radius() > half_span) {
    return InvalidArgument("env.circle_radius = " + Num(env.circle_radius()) +
                           ": the circle (plus uav.collision_radius) must fit in the arena (half-width " +
                           Num(half_span) + ")");
  }
  CFSNAV_RETURN_IF_ERROR(Below("env.circle_height", env.circle_height(), "env.arena_z", env.arena_z()));
  if (env.initialisation() == config::EnvConfig::CIRCLE_JITTER) {
    if (env.circle_radius() + env.circle_jitter_position_m() + c.uav().collision_radius() > half_span) {
      return InvalidArgument("env.circle_jitter_position_m = " + Num(env.circle_jitter_position_m()) +
                             ": the jittered circle (env.circle_radius " + Num(env.circle_radius()) +
                             " plus uav.collision_radius) must fit in the arena (half-width " + Num(half_span) + ")");
    }
    const double low = env.circle_height() - env.circle_jitter_height_m(),
                 high = env.circle_height() + env.circle_jitter_height_m();
    if (low <= c.uav().collision_radius() || high + c.uav().collision_radius() >= env.arena_z()) {
      return InvalidArgument("env.circle_jitter_height_m = " + Num(env.circle_jitter_height_m()) +
                             ": starts at env.circle_height " + Num(env.circle_height()) +
                             " plus or minus it (and uav.collision_radius) must stay between the ground and "
                             "env.arena_z (" +
                             Num(env.arena_z()) + ")");
    }
  }
  if (env.initialisation() == config::EnvConfig::DISC && 0.5 * env.min_start_goal_distance() >= env.circle_radius()) {
    return InvalidArgument("env.min_start_goal_distance = " + Num(env.min_start_goal_distance()) +
                           ": the disc (env.circle_radius " + Num(env.circle_radius()) +
                           ") has no start that far from its mirrored goal");
  }
  if (env.head_on_pairs_level() && env.head_on_pair_fraction() == 0) {
    return InvalidArgument("env.head_on_pairs_level = true: no pair is drawn head-on (env.head_on_pair_fraction = 0)");
  }
  CFSNAV_RETURN_IF_ERROR(Below("env.scenery.edge_near_m", env.scenery().edge_near_m(), "env.scenery.edge_far_m",
                               env.scenery().edge_far_m()));
  const double substeps = env.action_period_s() * env.physics_rate_hz();
  if (std::abs(substeps - std::round(substeps)) > 1e-3) {
    return InvalidArgument("env.action_period_s = " + Num(env.action_period_s()) +
                           ": must be a whole number of physics steps (env.physics_rate_hz = " +
                           std::to_string(env.physics_rate_hz()) + ")");
  }
  return Status::Ok();
}

Status CheckRealism(const config::Config& c) {
  const auto& r = c.realism();
  if (r.command_latency_jitter_s() > r.command_latency_s()) {
    return InvalidArgument("realism.command_latency_jitter_s = " + Num(r.command_latency_jitter_s()) +
                           ": must be <= realism.command_latency_s (" + Num(r.command_latency_s()) +
                           "): a command cannot take effect before it was computed");
  }
  return Status::Ok();
}

Status CheckNetwork(const config::Config& c) {
  const auto& net = c.network();
  CFSNAV_RETURN_IF_ERROR(Below("network.log_std_min", net.log_std_min(), "network.log_std_max", net.log_std_max()));
  const auto& cfs = net.cfs();
  if (cfs.enabled() && !cfs.on_visual_latent() && !cfs.on_actor_input() && !cfs.on_hidden1() && !cfs.on_hidden2()) {
    return InvalidArgument(
        "network.cfs.enabled = true: at least one of on_visual_latent, "
        "on_actor_input, on_hidden1, on_hidden2 must be true");
  }
  if (cfs.eps_start() > 0) {
    if (cfs.gate() == config::CfsConfig::HARD_CONCRETE) {
      return InvalidArgument("network.cfs.eps_start = " + Num(cfs.eps_start()) +
                             ": the HARD_CONCRETE gate has no eps to schedule");
    }
    if (cfs.eps_start() <= cfs.eps()) {
      return InvalidArgument("network.cfs.eps_start = " + Num(cfs.eps_start()) + ": must be above network.cfs.eps (" +
                             Num(cfs.eps()) + "), the value it anneals to");
    }
    if (cfs.eps_anneal_updates() < 1) {
      return InvalidArgument("network.cfs.eps_anneal_updates = " + std::to_string(cfs.eps_anneal_updates()) +
                             ": must be >= 1 with network.cfs.eps_start set");
    }
  }
  if (cfs.l0_weight() > 0 && cfs.gate() != config::CfsConfig::HARD_CONCRETE) {
    return InvalidArgument("network.cfs.l0_weight = " + Num(cfs.l0_weight()) +
                           ": only the HARD_CONCRETE gate has an L0 penalty (network.cfs.gate)");
  }
  if (cfs.l0_anneal_updates() > 0 && cfs.l0_weight() <= 0) {
    return InvalidArgument("network.cfs.l0_anneal_updates = " + std::to_string(cfs.l0_anneal_updates()) +
                           ": schedules an L0 penalty, but network.cfs.l0_weight is 0");
  }
  // The decoder's last transposed conv restores both sides with one output padding.
  if (c.camera().width() % 2 != c.camera().height() % 2) {
    return InvalidArgument("camera.width = " + std::to_string(c.camera().width()) +
                           ": must have the parity of camera.height (" + std::to_string(c.camera().height()) +
                           ") for the RAE decoder");
  }
  for (const auto& [name, size] :
       {std::pair<const char*, int>{"camera.width", c.camera().width()}, {"camera.height", c.camera().height()}}) {
    if (EncoderOutputSize(size, net.num_conv_layers()) < 1) {
      return InvalidArgument(std::string(name) + " = " + std::to_string(size) +
                             ": too small for network.num_conv_layers = " + std::to_string(net.num_conv_layers()));
    }
  }
  return Status::Ok();
}

bool IsLoopback(const std::string& address) {
  return address == "localhost" || address == "::1" || address.rfind("127.", 0) == 0;
}

Status CheckRest(const config::Config& c) {
  CFSNAV_RETURN_IF_ERROR(Below("uav.min_forward_speed", c.uav().min_forward_speed(), "uav.max_forward_speed",
                               c.uav().max_forward_speed()));
  CFSNAV_RETURN_IF_ERROR(Below("camera.min_range", c.camera().min_range(), "camera.max_range", c.camera().max_range()));
  if (c.camera().depth_bits() != 8 && c.camera().depth_bits() != 16) {
    return InvalidArgument("camera.depth_bits = " + std::to_string(c.camera().depth_bits()) + ": must be 8 or 16");
  }
  const auto& r = c.replay();
  if (r.min_size_to_sample() > r.capacity()) {
    return InvalidArgument("replay.min_size_to_sample = " + std::to_string(r.min_size_to_sample()) +
                           ": must be <= replay.capacity (" + std::to_string(r.capacity()) + ")");
  }
  if (r.min_size_to_sample() < c.sac().batch_size()) {
    return InvalidArgument("replay.min_size_to_sample = " + std::to_string(r.min_size_to_sample()) +
                           ": must be >= sac.batch_size (" + std::to_string(c.sac().batch_size()) + ")");
  }
  if (c.learner().run_dir().empty()) return InvalidArgument("learner.run_dir = \"\": must not be empty");
  if (c.eval().every_updates() % c.checkpoint().every_updates() != 0) {
    return InvalidArgument("eval.every_updates = " + std::to_string(c.eval().every_updates()) +
                           ": must be a multiple of checkpoint.every_updates (" +
                           std::to_string(c.checkpoint().every_updates()) + "): it evaluates checkpoints");
  }
  const std::string& prefix = c.transport().topic_prefix();
  if (prefix.empty() || prefix.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_/") !=
                            std::string::npos) {
    return InvalidArgument("transport.topic_prefix = \"" + prefix +
                           "\": must be non-empty letters, digits, '_' or '/'");
  }
  const auto& d = c.dashboard();
  if (!d.access_token().empty() && !d.access_token_file().empty()) {
    return InvalidArgument("dashboard.access_token_file = \"" + d.access_token_file() +
                           "\": give the token either there or in dashboard.access_token, not both");
  }
  if (d.enabled() && !IsLoopback(d.bind_address()) && d.access_token().empty() && d.access_token_file().empty()) {
    return InvalidArgument("dashboard.bind_address = \"" + d.bind_address() +
                           "\": a non-loopback address needs dashboard.access_token_file (or access_token)");
  }
  if (const auto level = ParseLogLevel(c.logging().level()); !level.ok()) {
    return InvalidArgument("logging.level = \"" + c.logging().level() +
                           "\": must be one of trace, debug, info, warn, error, critical, off");
  }
  return Status::Ok();
}

}  // namespace

int EncoderOutputSize(int size, int num_conv_layers) {
  int s = (size - 3) / 2 + 1;
  for (int i = 1; i < num_conv_layers; ++i) s -= 2;
  return size < 3 ? 0 : s;
}

Status Validate(const config::Config& config) {
  // LoadConfigFile resolves a file's base; one left here came from a text (--set base=...).
  if (config.has_base()) {
    return InvalidArgument("base = \"" + config.base() +
                           "\": only a config file names a base, resolved when it is read");
  }
  CFSNAV_RETURN_IF_ERROR(CheckRanges(config, ""));
  CFSNAV_RETURN_IF_ERROR(CheckEnv(config));
  CFSNAV_RETURN_IF_ERROR(CheckNetwork(config));
  CFSNAV_RETURN_IF_ERROR(CheckRealism(config));
  return CheckRest(config);
}

}  // namespace cfsnav
