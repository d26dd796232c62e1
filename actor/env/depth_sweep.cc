#include "actor/env/depth_sweep.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <tuple>

#include "actor/env/bullet_world.h"
#include "actor/env/depth_cameras.h"

namespace cfsnav::actor::env {
namespace {

// Images between two redraws of the obstacles.
constexpr int kImagesPerEpisode = 16;
// Tries at a clear position before a pose kind gives up for one camera.
constexpr int kTries = 200;

enum class PoseKind { kVolume, kSwarm, kNearItem, kTileEdge };
constexpr PoseKind kPoseKinds[] = {PoseKind::kVolume, PoseKind::kSwarm, PoseKind::kNearItem, PoseKind::kTileEdge};

const char* PoseKindName(PoseKind kind) {
  switch (kind) {
    case PoseKind::kVolume:
      return "volume";
    case PoseKind::kSwarm:
      return "swarm";
    case PoseKind::kNearItem:
      return "near item";
    case PoseKind::kTileEdge:
      return "tile edge";
  }
  return "?";
}

const char* KindName(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::kBox:
      return "box";
    case PrimitiveKind::kSphere:
      return "sphere";
    case PrimitiveKind::kCylinder:
      return "cylinder";
    case PrimitiveKind::kTriangularPrism:
      return "prism";
    case PrimitiveKind::kCone:
      return "cone";
    case PrimitiveKind::kQuadrotor:
      return "quadrotor";
    case PrimitiveKind::kTerrain:
      return "terrain";
  }
  return "?";
}

const char* RoleName(PrimitiveRole role) {
  switch (role) {
    case PrimitiveRole::kObstacle:
      return "obstacle";
    case PrimitiveRole::kScenery:
      return "scenery";
    case PrimitiveRole::kGround:
      return "ground";
  }
  return "?";
}

// quadrotor.h's parts: the hub, then an arm and a rotor per corner.
const char* QuadrotorPartName(int part) { return part == 0 ? "hub" : part % 2 == 1 ? "arm" : "rotor"; }

std::string Category(const RayHit& hit, const Geometry& statics) {
  if (hit.uav >= 0) return "uav";
  if (hit.primitive < 0) return "nothing";
  const Primitive& p = statics[hit.primitive];
  return std::string(RoleName(p.role)) + " " + KindName(p.kind);
}

std::string Describe(const RayHit& hit, const Geometry& statics) {
  char buf[256];
  if (hit.uav >= 0) {
    std::snprintf(buf, sizeof(buf), "UAV %d's %s (part %d)", hit.uav, QuadrotorPartName(hit.part), hit.part);
    return buf;
  }
  if (hit.primitive < 0) return "nothing within range";
  const Primitive& p = statics[hit.primitive];
  if (p.kind == PrimitiveKind::kTerrain) {
    std::snprintf(buf, sizeof(buf), "terrain, triangle %d", hit.part);
    return buf;
  }
  std::snprintf(buf, sizeof(buf), "%s %s #%d at (%.2f, %.2f, %.2f), size (%.2f, %.2f, %.2f), yaw %.2f%s%s",
                RoleName(p.role), KindName(p.kind), hit.primitive, p.center.x(), p.center.y(), p.center.z(), p.size.x(),
                p.size.y(), p.size.z(), p.yaw, p.kind == PrimitiveKind::kQuadrotor ? ", " : "",
                p.kind == PrimitiveKind::kQuadrotor ? QuadrotorPartName(hit.part) : "");
  return buf;
}

// One surface for the silhouette test: a primitive (a terrain whole), a compound's part, a
// UAV's part, or nothing.
std::tuple<int, int, int> Surface(const RayHit& hit, const Geometry& statics) {
  const bool terrain = hit.primitive >= 0 && statics[hit.primitive].kind == PrimitiveKind::kTerrain;
  return {hit.uav, hit.primitive, terrain ? -1 : hit.part};
}

class PoseDrawer {
 public:
  PoseDrawer(const SwarmSpec& spec, uint64_t seed) : spec_(spec), rng_(seed) {}

  void SetStatics(const Geometry* statics) {
    statics_ = statics;
    items_.clear();
    for (const Primitive& p : *statics) {
      if (p.role != PrimitiveRole::kGround) items_.push_back(&p);
    }
  }

  // n camera poses (UAV i carries camera i), each at least a UAV radius from every surface.
  Expected<std::vector<CameraPose>> Draw(PoseKind kind, int n) {
    std::vector<CameraPose> poses;
    const Eigen::Vector3d centre = VolumePoint(0.3, spec_.arena.z);
    for (int i = 0; i < n; ++i) {
      bool placed = false;
      for (int t = 0; t < kTries && !placed; ++t) {
        CameraPose pose = Candidate(kind, centre);
        pose.uav = i;
        if (!Clear(pose.position, poses)) continue;
        poses.push_back(pose);
        placed = true;
      }
      // Where a kind has no room (a crowded corner), a plain volume pose instead.
      for (int t = 0; t < kTries && !placed; ++t) {
        CameraPose pose{VolumePoint(0.3, spec_.arena.z), Yaw(), i};
        if (!Clear(pose.position, poses)) continue;
        poses.push_back(pose);
        placed = true;
      }
      if (!placed)
        return Internal("depth sweep: no clear camera position found in " + std::to_string(2 * kTries) + " tries");
    }
    return poses;
  }

 private:
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double Yaw() { return Uniform(-std::numbers::pi, std::numbers::pi); }
  double Ground(double x, double y) const { return spec_.terrain->HeightAt(x, y); }

  Eigen::Vector3d VolumePoint(double low, double high) {
    const double x = Uniform(-0.5 * spec_.arena.x, 0.5 * spec_.arena.x);
    const double y = Uniform(-0.5 * spec_.arena.y, 0.5 * spec_.arena.y);
    return {x, y, Ground(x, y) + Uniform(low, high)};
  }

  CameraPose Candidate(PoseKind kind, const Eigen::Vector3d& centre) {
    const double half_fov = 0.5 * spec_.camera.horizontal_fov;
    switch (kind) {
      case PoseKind::kVolume:
        return {VolumePoint(0.3, spec_.arena.z), Yaw(), -1};
      case PoseKind::kSwarm: {
        // Within 3 m of the cluster's centre, facing it: the others' bodies fill the images.
        Eigen::Vector3d p = centre + Eigen::Vector3d(Uniform(-3, 3), Uniform(-3, 3), Uniform(-1, 1));
        p.z() = std::max(p.z(), Ground(p.x(), p.y()) + 0.3);
        const Eigen::Vector3d to = centre - p;
        return {p, std::atan2(to.y(), to.x()) + Uniform(-half_fov, half_fov), -1};
      }
      case PoseKind::kNearItem: {
        if (items_.empty()) return {VolumePoint(0.3, spec_.arena.z), Yaw(), -1};
        const Primitive& item = *items_[std::uniform_int_distribution<std::size_t>(0, items_.size() - 1)(rng_)];
        const double bearing = Yaw();
        const double r = item.FootprintRadius() + spec_.uav_radius + Uniform(0.05, 3.0);
        const double x = item.center.x() + r * std::cos(bearing), y = item.center.y() + r * std::sin(bearing);
        const double ground = Ground(x, y);
        const double low = std::max(ground + 0.3, item.center.z() - 0.5 * item.size.z());
        const double high = std::max(low, std::min(ground + spec_.arena.z + 2, item.center.z() + 0.5 * item.size.z()));
        return {{x, y, Uniform(low, high)}, bearing + std::numbers::pi + Uniform(-half_fov, half_fov), -1};
      }
      case PoseKind::kTileEdge: {
        const Terrain& terrain = *spec_.terrain;
        if (terrain.flat()) return {VolumePoint(0.3, 1.0), Yaw(), -1};
        // Near a tile's edge, low over the ground, where the tiles' seams fill the lower rows.
        const double tile = terrain.TileSide();
        const bool along_x = Uniform(0, 1) < 0.5;
        const double lo = along_x ? terrain.XMin() : terrain.YMin(), hi = along_x ? terrain.XMax() : terrain.YMax();
        const int edges = std::max(1, static_cast<int>(std::floor((hi - lo) / tile)) - 1);
        const double edge = lo + tile * (1 + std::uniform_int_distribution<int>(0, edges - 1)(rng_)) + Uniform(-1, 1);
        const double other =
            Uniform(along_x ? terrain.YMin() : terrain.XMin(), along_x ? terrain.YMax() : terrain.XMax());
        const double x = along_x ? edge : other, y = along_x ? other : edge;
        return {{x, y, Ground(x, y) + Uniform(0.3, 1.5)}, Yaw(), -1};
      }
    }
    return {VolumePoint(0.3, spec_.arena.z), Yaw(), -1};
  }

  bool Clear(const Eigen::Vector3d& p, const std::vector<CameraPose>& others) const {
    // Quadrotor bodies reach 1.05 radii from their centre (rotor rims and hub corners).
    const double r = spec_.uav_radius;
    for (const Primitive& s : *statics_) {
      if (s.ClearanceTo(p) < r) return false;
    }
    for (const CameraPose& o : others) {
      if ((o.position - p).norm() < 2.2 * r) return false;
    }
    return true;
  }

  const SwarmSpec& spec_;
  std::mt19937_64 rng_;
  const Geometry* statics_ = nullptr;
  std::vector<const Primitive*> items_;
};

void KeepWorst(const SweepPixel& pixel, int keep, std::vector<SweepPixel>* worst) {
  if (keep <= 0) return;
  if (static_cast<int>(worst->size()) == keep && worst->back().error >= pixel.error) return;
  const auto at = std::upper_bound(worst->begin(), worst->end(), pixel,
                                   [](const SweepPixel& a, const SweepPixel& b) { return a.error > b.error; });
  worst->insert(at, pixel);
  if (static_cast<int>(worst->size()) > keep) worst->pop_back();
}

}  // namespace

config::Config SweepConfig(config::EnvConfig::Scene scene, int uavs, int size) {
  config::Config c;
  c.mutable_env()->set_scene(scene);
  c.mutable_env()->set_num_uavs(uavs);
  for (auto shape : {config::ObstacleSpec::CUBE, config::ObstacleSpec::SPHERE, config::ObstacleSpec::TRIANGLE,
                     config::ObstacleSpec::CYLINDER, config::ObstacleSpec::UAV}) {
    auto* o = c.mutable_env()->add_obstacles();
    o->set_shape(shape);
    o->set_count(2);
  }
  c.mutable_camera()->set_width(size);
  c.mutable_camera()->set_height(size);
  return c;
}

Expected<SweepReport> SweepDepthCameras(const config::Config& config, const CameraFactory& factory,
                                        const SweepOptions& options) {
  if (factory == nullptr)
    return InvalidArgument("SweepDepthCameras: no camera factory (the ray cast is the reference)");
  if (options.poses < 1) return InvalidArgument("SweepDepthCameras: poses " + std::to_string(options.poses) + " < 1");
  CFSNAV_ASSIGN_OR_RETURN(auto env, SwarmEnv::Create(config, options.seed));
  const SwarmSpec& spec = env->spec();
  const obs::CameraModel model = spec.camera.RayModel();
  CFSNAV_ASSIGN_OR_RETURN(std::unique_ptr<DepthCameras> cameras, factory(model));
  const int n = env->num_uavs();
  BulletWorld world(spec.background, n, spec.uav_radius);
  // The reference casts a ring of one pixel beyond the image too (the same focal length and
  // pixel centres), so that a silhouette just outside the image excludes its border pixels.
  obs::CameraModel ringed = model;
  ringed.width = model.width + 2;
  ringed.height = model.height + 2;
  ringed.horizontal_fov = 2.0 * std::atan(0.5 * ringed.width / model.focal_px());
  RayCastCameras reference(&world, ringed);
  PoseDrawer drawer(spec, options.seed);

  const int w = model.width, h = model.height, rw = ringed.width;
  const std::size_t pixels = static_cast<std::size_t>(w) * h,
                    ringed_pixels = static_cast<std::size_t>(rw) * ringed.height;
  std::vector<float> seen(n * pixels), cast(n * ringed_pixels);
  std::vector<RayHit> hits(n * ringed_pixels);
  std::vector<Eigen::Vector3d> positions(n);
  std::vector<double> yaws(n);
  std::vector<char> visible(n, 1);
  Geometry statics;
  std::map<std::string, long> disagreeing;
  SweepReport report;
  const int batches = (options.poses + n - 1) / n;
  const int batches_per_episode = std::max(1, kImagesPerEpisode / n);
  for (int batch = 0; batch < batches; ++batch) {
    if (batch % batches_per_episode == 0) {
      CFSNAV_RETURN_IF_ERROR(env->Reset(options.seed * 100003 + batch / batches_per_episode));
      statics = spec.background;
      statics.insert(statics.end(), env->obstacles().begin(), env->obstacles().end());
      world.SetObstacles(env->obstacles());
      CFSNAV_RETURN_IF_ERROR(cameras->SetStatics(statics));
      drawer.SetStatics(&statics);
    }
    const PoseKind kind = kPoseKinds[batch % std::size(kPoseKinds)];
    CFSNAV_ASSIGN_OR_RETURN(const std::vector<CameraPose> poses, drawer.Draw(kind, n));
    // In a swarm, one UAV is removed: neither seen nor collided with, though its camera renders.
    for (int i = 0; i < n; ++i) {
      positions[i] = poses[i].position;
      yaws[i] = poses[i].yaw;
      visible[i] = !(kind == PoseKind::kSwarm && i == n - 1);
      world.SetUavEnabled(i, visible[i]);
      world.SetUavPose(i, positions[i], yaws[i]);
    }
    const SwarmView view{poses, positions, visible, spec.uav_radius, yaws};
    CFSNAV_RETURN_IF_ERROR(cameras->Render(view, seen));
    CFSNAV_RETURN_IF_ERROR(reference.Render(view, cast, hits));

    const int images = std::min(n, options.poses - batch * n);
    for (int i = 0; i < images; ++i) {
      // Pixel (u, v) of image i: seen[at(u, v)], and the reference's (u + 1, v + 1) in its ring.
      const auto ref = [&](int u, int v) { return i * ringed_pixels + static_cast<std::size_t>(v + 1) * rw + u + 1; };
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          const std::size_t p = i * pixels + static_cast<std::size_t>(v) * w + u, r = ref(u, v);
          ++report.pixels;
          const auto surface = Surface(hits[r], statics);
          bool silhouette = false;
          for (int dv = -1; dv <= 1 && !silhouette; ++dv) {
            for (int du = -1; du <= 1 && !silhouette; ++du) {
              silhouette = Surface(hits[ref(u + du, v + dv)], statics) != surface;
            }
          }
          if (silhouette) {
            ++report.silhouette;
            continue;
          }
          ++report.compared;
          report.on_geometry += hits[r].hit() && cast[r] < model.max_range;
          const double error = std::abs(static_cast<double>(seen[p]) - cast[r]);
          if (error <= options.abs_tolerance + options.rel_tolerance * cast[r]) {
            ++report.agreeing;
          } else {
            ++disagreeing[Category(hits[r], statics)];
          }
          if (report.worst.size() < static_cast<std::size_t>(options.worst) || error > report.worst.back().error) {
            KeepWorst({error, seen[p], cast[r], poses[i].position, poses[i].yaw, batch * n + i, u, v,
                       PoseKindName(kind), Describe(hits[r], statics)},
                      options.worst, &report.worst);
          }
        }
      }
    }
  }
  report.disagreeing_by_object.assign(disagreeing.begin(), disagreeing.end());
  std::sort(report.disagreeing_by_object.begin(), report.disagreeing_by_object.end(),
            [](const auto& a, const auto& b) { return a.second > b.second; });
  return report;
}

}  // namespace cfsnav::actor::env
