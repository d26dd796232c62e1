#include "actor/env/depth_sweep.h"

#include <gtest/gtest.h>

#include "actor/env/render/cameras_for_config.h"
#include "actor/env/render/depth_renderer.h"
#include "actor/env/render/embree_depth_cameras.h"

namespace cfsnav::actor::env::render {
namespace {

struct SweepCase {
  config::CameraConfig::Backend backend;
  config::EnvConfig::Scene scene;
};

class DepthSweepTest : public ::testing::TestWithParam<SweepCase> {};

// The fixed-seed subset of cfsnav-depth-sweep's 1000 poses: 48 images (every pose kind) per
// backend and scene hold the same pass mark, 99.9 % of the pixels away from silhouettes
// within 2 cm + 1 % of Bullet's ray cast.
TEST_P(DepthSweepTest, AgreesWithBulletsRayCastAwayFromSilhouettes) {
  config::Config c = env::SweepConfig(GetParam().scene, 8, 64);
  c.mutable_camera()->set_backend(GetParam().backend);
  env::SweepOptions options;
  options.poses = 48;
  options.seed = 7;
  options.worst = 3;
  auto report = env::SweepDepthCameras(c, CamerasForConfig(c), options);
  ASSERT_TRUE(report.ok()) << report.status().message();
  for (const auto& p : report->worst) {
    std::printf("  %.3f m off (camera %.3f, ray cast %.3f), %s pose, pixel (%d, %d): %s\n", p.error, p.camera,
                p.ray_cast, p.pose_kind.c_str(), p.u, p.v, p.object.c_str());
  }
  EXPECT_EQ(report->pixels, 48 * 64 * 64);
  EXPECT_GT(report->compared, report->pixels / 2);
  EXPECT_GT(report->on_geometry, report->compared / 4);
  EXPECT_GE(report->agreement(), 0.999) << report->compared - report->agreeing << " of " << report->compared
                                        << " pixels disagree";
}

INSTANTIATE_TEST_SUITE_P(EveryBackendAndScene, DepthSweepTest,
                         ::testing::Values(SweepCase{config::CameraConfig::EGL, config::EnvConfig::PLAYGROUND},
                                           SweepCase{config::CameraConfig::EGL, config::EnvConfig::GRASSLAND},
                                           SweepCase{config::CameraConfig::EGL, config::EnvConfig::SNOW_MOUNTAIN},
                                           SweepCase{config::CameraConfig::EGL, config::EnvConfig::FOREST},
                                           SweepCase{config::CameraConfig::EMBREE, config::EnvConfig::PLAYGROUND},
                                           SweepCase{config::CameraConfig::EMBREE, config::EnvConfig::GRASSLAND},
                                           SweepCase{config::CameraConfig::EMBREE, config::EnvConfig::SNOW_MOUNTAIN},
                                           SweepCase{config::CameraConfig::EMBREE, config::EnvConfig::FOREST}),
                         [](const ::testing::TestParamInfo<SweepCase>& info) {
                           return config::CameraConfig::Backend_Name(info.param.backend) + "_" +
                                  config::EnvConfig::Scene_Name(info.param.scene);
                         });

TEST(DepthSweepTest, RefusesTheReferenceAsTheCameraUnderTest) {
  EXPECT_EQ(env::SweepDepthCameras(env::SweepConfig(config::EnvConfig::PLAYGROUND, 2, 16), nullptr, {}).status().code(),
            StatusCode::kInvalidArgument);
}

TEST(EmbreeDepthCamerasTest, SkipsItsOwnBodyAndSeesAnotherUav) {
  obs::CameraModel model = obs::CameraModel::FromConfig(config::CameraConfig());
  model.width = model.height = 16;
  auto cameras = EmbreeDepthCameras::Create(model);
  ASSERT_TRUE(cameras.ok()) << cameras.status().message();
  ASSERT_TRUE((*cameras)->SetStatics({}).ok());
  // UAV 0 at the origin facing +x; UAV 1 3 m ahead of it; bodies 2 m across, so that the
  // camera sits inside its own.
  const double radius = 1.0;
  const std::vector<env::CameraPose> poses = {{{0, 0, 2}, 0.0, 0}};
  const std::vector<Eigen::Vector3d> positions = {{0, 0, 2}, {3, 0, 2}};
  std::vector<char> visible = {1, 1};
  std::vector<float> out(16 * 16);
  ASSERT_TRUE((*cameras)->Render({poses, positions, visible, radius}, out).ok());
  // The pixel just below and right of the centre: UAV 1's hub, 0.56 m wide, its face at 2.72 m.
  EXPECT_NEAR(out[8 * 16 + 8], 2.72f, 1e-3f);
  visible[1] = 0;  // removed: not seen
  ASSERT_TRUE((*cameras)->Render({poses, positions, visible, radius}, out).ok());
  EXPECT_EQ(out[8 * 16 + 8], static_cast<float>(model.max_range));
  std::vector<float> wrong(3);
  EXPECT_EQ((*cameras)->Render({poses, positions, visible, radius}, wrong).code(), StatusCode::kInvalidArgument);
}

// AUTO: Embree over a CPU rasteriser where there is scenery, EGL in the playground and on a GPU.
TEST(CamerasForConfigTest, AutoPicksEmbreeOverACpuRasteriserInScenesWithScenery) {
  config::Config c;
  c.mutable_env()->set_num_uavs(2);
  ASSERT_EQ(c.camera().backend(), config::CameraConfig::AUTO);  // the default
  const obs::CameraModel model = obs::CameraModel::FromConfig(c.camera());
  auto egl = EglDepthCameras::Create(model, 2);
  ASSERT_TRUE(egl.ok()) << egl.status().message();
  for (const auto scene : {config::EnvConfig::PLAYGROUND, config::EnvConfig::FOREST}) {
    c.mutable_env()->set_scene(scene);
    auto cameras = CamerasForConfig(c)(model);
    ASSERT_TRUE(cameras.ok()) << cameras.status().message();
    const bool embree = dynamic_cast<EmbreeDepthCameras*>(cameras->get()) != nullptr;
    EXPECT_EQ(embree, (*egl)->software() && scene != config::EnvConfig::PLAYGROUND)
        << config::EnvConfig::Scene_Name(scene) << ", " << (*egl)->description();
  }
}

}  // namespace
}  // namespace cfsnav::actor::env::render
