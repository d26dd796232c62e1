#include "actor/env/render/embree_depth_cameras.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>

#include "actor/env/quadrotor.h"
#include "actor/env/render/meshes.h"

namespace cfsnav::actor::env::render {
namespace {

constexpr int kTile = 4;  // 4 x 4 pixels: one 16-ray packet

// Instance masks: UAV u < 31 has bit u, later UAVs share bit 31, the statics have every bit. A
// camera's rays leave out its own UAV's bit, so that Embree does not even enter that instance:
// a ray starting inside its own body and filtered hit by hit cost 55 ns, against 14 ns masked
// (8 UAVs in view; 5 ns with none). The filter below still skips the own body of a UAV sharing
// bit 31.
constexpr int kMaskedUavs = 31;
unsigned UavMask(int uav) { return 1u << std::min(uav, kMaskedUavs); }

// The context a camera's rays carry: which instance is its own body.
struct CameraContext {
  RTCIntersectContext context;  // first: Embree hands back a pointer to it
  unsigned own_instance = RTC_INVALID_GEOMETRY_ID;
};

// On the quadrotor mesh: a hit inside the camera's own instance is no hit.
void SkipOwnBody(const RTCFilterFunctionNArguments* args) {
  const auto* camera = reinterpret_cast<const CameraContext*>(args->context);
  if (args->context->instID[0] != camera->own_instance) return;
  for (unsigned i = 0; i < args->N; ++i) args->valid[i] = 0;
}

void OnError(void* user, RTCError, const char* message) { *static_cast<std::string*>(user) = message; }

}  // namespace

struct EmbreeDepthCameras::Handles {
  RTCDevice device = nullptr;
  std::string error;  // the device's latest error message (OnError)
  RTCScene statics = nullptr, quadrotor = nullptr, top = nullptr;
  unsigned statics_mesh = RTC_INVALID_GEOMETRY_ID;  // in `statics`
  std::vector<RTCGeometry> uavs;                    // instances of `quadrotor` in `top`
  std::vector<unsigned> uav_ids;
  std::vector<char> uav_enabled;

  ~Handles() {
    for (RTCGeometry g : uavs) rtcReleaseGeometry(g);
    if (top != nullptr) rtcReleaseScene(top);
    if (quadrotor != nullptr) rtcReleaseScene(quadrotor);
    if (statics != nullptr) rtcReleaseScene(statics);
    if (device != nullptr) rtcReleaseDevice(device);
  }

  Status Check(const char* what) {
    const RTCError e = rtcGetDeviceError(device);
    if (e == RTC_ERROR_NONE) return Status::Ok();
    return Internal(std::string("Embree: ") + what + " failed (error " + std::to_string(static_cast<int>(e)) +
                    (error.empty() ? "" : ": " + error) + ")");
  }

  // A triangle mesh of `triangles` (x, y, z per vertex, 3 vertices each), attached to `scene`,
  // with an intersection filter when one is given. A failed allocation shows in Check().
  unsigned AttachMesh(RTCScene scene, const std::vector<float>& triangles, RTCFilterFunctionN filter = nullptr) {
    RTCGeometry mesh = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    const std::size_t vertices = triangles.size() / 3;
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(mesh, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices));
    auto* index = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(mesh, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), vertices / 3));
    if (v != nullptr && index != nullptr) {
      std::copy(triangles.begin(), triangles.end(), v);
      for (std::size_t k = 0; k < vertices; ++k) index[k] = static_cast<unsigned>(k);
    }
    if (filter != nullptr) rtcSetGeometryIntersectFilterFunction(mesh, filter);
    rtcCommitGeometry(mesh);
    const unsigned id = rtcAttachGeometry(scene, mesh);
    rtcReleaseGeometry(mesh);
    return id;
  }

  RTCGeometry Instance(RTCScene of) {
    RTCGeometry instance = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(instance, of);
    rtcSetGeometryTimeStepCount(instance, 1);
    return instance;
  }
};

namespace {

// mesh (unit) placed by `model`, appended to `out`.
void AppendPlaced(const std::vector<float>& mesh, const Eigen::Matrix4f& model, std::vector<float>* out) {
  for (std::size_t k = 0; k + 2 < mesh.size(); k += 3) {
    const Eigen::Vector3f p =
        model.topLeftCorner<3, 3>() * Eigen::Vector3f(mesh[k], mesh[k + 1], mesh[k + 2]) + model.topRightCorner<3, 1>();
    out->insert(out->end(), {p.x(), p.y(), p.z()});
  }
}

void SetTransform(RTCGeometry instance, const Eigen::Matrix4f& model) {
  const Eigen::Matrix<float, 3, 4> m = model.topRows<3>();  // column-major, as Embree's FLOAT3X4_COLUMN_MAJOR
  rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m.data());
}

}  // namespace

EmbreeDepthCameras::EmbreeDepthCameras(const obs::CameraModel& model)
    : model_(model), rtc_(std::make_unique<Handles>()) {
  directions_.reserve(static_cast<std::size_t>(model.width) * model.height);
  for (int v = 0; v < model.height; ++v) {
    for (int u = 0; u < model.width; ++u) directions_.push_back(model.PixelDirection(u, v).cast<float>());
  }
}

EmbreeDepthCameras::~EmbreeDepthCameras() = default;

Expected<std::unique_ptr<EmbreeDepthCameras>> EmbreeDepthCameras::Create(const obs::CameraModel& model) {
  std::unique_ptr<EmbreeDepthCameras> r(new EmbreeDepthCameras(model));
  CFSNAV_RETURN_IF_ERROR(r->Init());
  return r;
}

Status EmbreeDepthCameras::Init() {
  // One thread: an actor shares the machine's cores with the learner and the other actors.
  rtc_->device = rtcNewDevice("threads=1");
  if (rtc_->device == nullptr) {
    return Internal("Embree: rtcNewDevice failed (error " +
                    std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(rtc_->device, OnError, &rtc_->error);
  if (rtcGetDeviceProperty(rtc_->device, RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED) == 0) {
    return Internal(
        "Embree was built without filter functions (EMBREE_FILTER_FUNCTION): a camera cannot skip its "
        "own body");
  }
  description_ = "Embree " + std::to_string(rtcGetDeviceProperty(rtc_->device, RTC_DEVICE_PROPERTY_VERSION_MAJOR)) +
                 "." + std::to_string(rtcGetDeviceProperty(rtc_->device, RTC_DEVICE_PROPERTY_VERSION_MINOR)) + "." +
                 std::to_string(rtcGetDeviceProperty(rtc_->device, RTC_DEVICE_PROPERTY_VERSION_PATCH)) +
                 (rtcGetDeviceProperty(rtc_->device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0
                      ? ", native 16-wide packets"
                      : ", emulated 16-wide packets") +
                 (rtcGetDeviceProperty(rtc_->device, RTC_DEVICE_PROPERTY_RAY_MASK_SUPPORTED) != 0
                      ? ""
                      : ", no ray masks (own bodies filtered: slower)");

  rtc_->statics = rtcNewScene(rtc_->device);
  rtcSetSceneBuildQuality(rtc_->statics, RTC_BUILD_QUALITY_MEDIUM);
  rtc_->quadrotor = rtcNewScene(rtc_->device);
  rtcSetSceneBuildQuality(rtc_->quadrotor, RTC_BUILD_QUALITY_HIGH);
  rtc_->AttachMesh(rtc_->quadrotor, UnitMesh(env::PrimitiveKind::kQuadrotor, Detail::kFine), SkipOwnBody);
  rtcCommitScene(rtc_->quadrotor);
  rtcCommitScene(rtc_->statics);  // empty until SetStatics

  rtc_->top = rtcNewScene(rtc_->device);
  rtcSetSceneFlags(rtc_->top, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(rtc_->top, RTC_BUILD_QUALITY_LOW);
  RTCGeometry statics = rtc_->Instance(rtc_->statics);
  SetTransform(statics, Eigen::Matrix4f::Identity());
  rtcCommitGeometry(statics);
  rtcAttachGeometry(rtc_->top, statics);
  rtcReleaseGeometry(statics);
  return rtc_->Check("scene set-up");
}

Status EmbreeDepthCameras::SetStatics(const env::Geometry& statics) {
  std::vector<float> triangles;
  for (const env::Primitive& p : statics) {
    if (p.kind == env::PrimitiveKind::kTerrain) {
      for (const env::Terrain::Tile& tile : p.terrain->Tiles()) {
        triangles.insert(triangles.end(), tile.triangles.begin(), tile.triangles.end());
      }
      continue;
    }
    AppendPlaced(UnitMesh(p.kind, Detail::kFine), ModelMatrix(p), &triangles);
  }
  if (rtc_->statics_mesh != RTC_INVALID_GEOMETRY_ID) rtcDetachGeometry(rtc_->statics, rtc_->statics_mesh);
  rtc_->statics_mesh = triangles.empty() ? RTC_INVALID_GEOMETRY_ID : rtc_->AttachMesh(rtc_->statics, triangles);
  rtcCommitScene(rtc_->statics);
  return rtc_->Check("statics BVH build");
}

unsigned EmbreeDepthCameras::UavInstance(int uav) {
  while (static_cast<int>(rtc_->uavs.size()) <= uav) {
    RTCGeometry instance = rtc_->Instance(rtc_->quadrotor);
    rtcSetGeometryMask(instance, UavMask(static_cast<int>(rtc_->uavs.size())));
    rtc_->uav_ids.push_back(rtcAttachGeometry(rtc_->top, instance));
    rtc_->uavs.push_back(instance);
    rtc_->uav_enabled.push_back(1);
  }
  return rtc_->uav_ids[uav];
}

Status EmbreeDepthCameras::Render(const env::SwarmView& view, std::span<float> out) {
  const std::size_t pixels = directions_.size();
  if (out.size() != view.cameras.size() * pixels) {
    return InvalidArgument("EmbreeDepthCameras::Render: output holds " + std::to_string(out.size()) + " values, need " +
                           std::to_string(view.cameras.size() * pixels));
  }
  const int uavs = static_cast<int>(view.uav_positions.size());
  for (int u = 0; u < std::max(uavs, static_cast<int>(rtc_->uavs.size())); ++u) {
    UavInstance(u);
    const bool enabled = u < uavs && view.uav_visible[u];
    if (enabled != static_cast<bool>(rtc_->uav_enabled[u])) {
      (enabled ? rtcEnableGeometry : rtcDisableGeometry)(rtc_->uavs[u]);
      rtc_->uav_enabled[u] = enabled;
    }
    if (!enabled) continue;
    const double yaw = u < static_cast<int>(view.uav_yaws.size()) ? view.uav_yaws[u] : 0.0;
    SetTransform(rtc_->uavs[u], ModelMatrix(env::Quadrotor(view.uav_positions[u], 2.0 * view.uav_radius, yaw,
                                                           env::PrimitiveRole::kObstacle)));
    rtcCommitGeometry(rtc_->uavs[u]);
  }
  rtcCommitScene(rtc_->top);
  CFSNAV_RETURN_IF_ERROR(rtc_->Check("UAV instances update"));

  const int w = model_.width, h = model_.height;
  const float near = static_cast<float>(model_.min_range), far = static_cast<float>(model_.max_range);
  RTCRayHit16 packet;
  alignas(64) int valid[16];
  for (std::size_t i = 0; i < view.cameras.size(); ++i) {
    const env::CameraPose& cam = view.cameras[i];
    CameraContext context;
    rtcInitIntersectContext(&context.context);
    context.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const bool own = cam.uav >= 0 && cam.uav < uavs;
    context.own_instance = own ? rtc_->uav_ids[cam.uav] : RTC_INVALID_GEOMETRY_ID;
    const unsigned mask = own && cam.uav < kMaskedUavs ? ~UavMask(cam.uav) : ~0u;
    const float c = static_cast<float>(std::cos(cam.yaw)), s = static_cast<float>(std::sin(cam.yaw));
    const Eigen::Vector3f origin = cam.position.cast<float>();
    float* image = &out[i * pixels];
    for (int ty = 0; ty < h; ty += kTile) {
      for (int tx = 0; tx < w; tx += kTile) {
        for (int k = 0; k < 16; ++k) {
          const int u = tx + k % kTile, v = ty + k / kTile;
          valid[k] = u < w && v < h ? -1 : 0;
          const Eigen::Vector3f& d = directions_[static_cast<std::size_t>(std::min(v, h - 1)) * w + std::min(u, w - 1)];
          packet.ray.org_x[k] = origin.x();
          packet.ray.org_y[k] = origin.y();
          packet.ray.org_z[k] = origin.z();
          packet.ray.dir_x[k] = c * d.x() - s * d.y();
          packet.ray.dir_y[k] = s * d.x() + c * d.y();
          packet.ray.dir_z[k] = d.z();
          packet.ray.tnear[k] = 0.0f;
          packet.ray.tfar[k] = far;  // forward component 1: t is z-depth
          packet.ray.time[k] = 0.0f;
          packet.ray.mask[k] = mask;
          packet.ray.id[k] = static_cast<unsigned>(k);
          packet.ray.flags[k] = 0;
          packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
          packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, rtc_->top, &context.context, &packet);
        for (int k = 0; k < 16; ++k) {
          if (valid[k] == 0) continue;
          const int u = tx + k % kTile, v = ty + k / kTile;
          const float depth = packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID ? packet.ray.tfar[k] : far;
          image[static_cast<std::size_t>(v) * w + u] = std::clamp(depth, near, far);
        }
      }
    }
  }
  return rtc_->Check("ray casting");
}

}  // namespace cfsnav::actor::env::render
