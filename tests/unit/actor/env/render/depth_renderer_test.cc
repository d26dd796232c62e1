#include "actor/env/render/depth_renderer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "actor/env/render/meshes.h"
#include "actor/env/swarm_env.h"

namespace cfsnav::actor::env::render {
namespace {

config::Config SceneConfig(config::EnvConfig::Scene scene) {
  config::Config c;
  c.mutable_env()->set_scene(scene);
  c.mutable_env()->set_num_uavs(8);
  for (auto shape : {config::ObstacleSpec::CUBE, config::ObstacleSpec::SPHERE, config::ObstacleSpec::TRIANGLE,
                     config::ObstacleSpec::CYLINDER, config::ObstacleSpec::UAV}) {
    auto* o = c.mutable_env()->add_obstacles();
    o->set_shape(shape);
    o->set_count(2);
  }
  c.mutable_camera()->set_width(64);
  c.mutable_camera()->set_height(64);
  return c;
}

std::vector<env::CameraPose> Poses(const env::SwarmEnv& env) {
  std::vector<env::CameraPose> poses;
  for (int i = 0; i < env.num_uavs(); ++i) poses.push_back({env.uavs()[i].position, env.uavs()[i].yaw, i});
  return poses;
}

class DepthRendererTest : public ::testing::TestWithParam<config::EnvConfig::Scene> {};

// >= 200 pixels per scene away from silhouette edges (the ray-cast 3x3 neighbourhood varies by
// less than 1 % of the range) agree within 1 % of the range (0.2 m of 20 m).
TEST_P(DepthRendererTest, AgreesWithBulletRayCastsAwayFromSilhouettes) {
  const config::Config c = SceneConfig(GetParam());
  auto env = env::SwarmEnv::Create(c, 3);
  ASSERT_TRUE(env.ok()) << env.status().message();
  ASSERT_TRUE((*env)->Reset(4).ok());
  const obs::CameraModel model = (*env)->spec().camera;
  auto egl = EglDepthCameras::Create(model, 8);
  ASSERT_TRUE(egl.ok()) << egl.status().message();
  env::Geometry statics = (*env)->spec().background;
  statics.insert(statics.end(), (*env)->obstacles().begin(), (*env)->obstacles().end());
  ASSERT_TRUE((*egl)->SetStatics(statics).ok());

  const auto poses = Poses(**env);
  std::vector<Eigen::Vector3d> positions;
  for (const auto& u : (*env)->uavs()) positions.push_back(u.position);
  const std::vector<char> visible(8, 1);
  std::vector<double> yaws;
  for (const auto& u : (*env)->uavs()) yaws.push_back(u.yaw);
  const env::SwarmView view{poses, positions, visible, c.uav().collision_radius(), yaws};
  const std::size_t pixels = 64 * 64;
  std::vector<float> rendered(8 * pixels);
  ASSERT_TRUE((*egl)->Render(view, rendered).ok());
  // The environment's own observation came from Bullet ray casts.
  const std::vector<float>& cast = (*env)->metric_depth();

  const double tolerance = 0.01 * model.max_range;
  int compared = 0, non_background = 0;
  double worst = 0;
  for (int cam = 0; cam < 8; ++cam) {
    for (int v = 1; v < 63; ++v) {
      for (int u = 1; u < 63; ++u) {
        const float centre = cast[cam * pixels + v * 64 + u];
        bool flat = true;
        for (int dv = -1; dv <= 1 && flat; ++dv) {
          for (int du = -1; du <= 1 && flat; ++du) {
            flat = std::abs(cast[cam * pixels + (v + dv) * 64 + u + du] - centre) < tolerance;
          }
        }
        if (!flat) continue;
        const double err = std::abs(rendered[cam * pixels + v * 64 + u] - centre);
        worst = std::max(worst, err);
        ++compared;
        non_background += centre < model.max_range;
        EXPECT_LT(err, tolerance) << "camera " << cam << " pixel (" << u << ", " << v << "): rendered "
                                  << rendered[cam * pixels + v * 64 + u] << " m, ray cast " << centre << " m";
      }
    }
  }
  std::printf("%s: %d pixels compared (%d on geometry), worst difference %.4f m (%s)\n",
              config::EnvConfig::Scene_Name(GetParam()).c_str(), compared, non_background, worst,
              (*egl)->description().c_str());
  EXPECT_GE(compared, 200);
  EXPECT_GE(non_background, 200);
  // The backgrounds differ in what the cameras see: against the same episode (same obstacles
  // and UAVs) in the playground, a share of the pixels changes depth.
  if (GetParam() == config::EnvConfig::PLAYGROUND) return;
  auto playground = env::SwarmEnv::Create(SceneConfig(config::EnvConfig::PLAYGROUND), 3);
  ASSERT_TRUE(playground.ok());
  ASSERT_TRUE((*playground)->Reset(4).ok());
  const std::vector<float>& plain = (*playground)->metric_depth();
  int differing = 0;
  for (std::size_t p = 0; p < cast.size(); ++p) differing += std::abs(cast[p] - plain[p]) > tolerance;
  std::printf("  pixels that differ from the playground: %d of %zu\n", differing, cast.size());
  EXPECT_GT(differing, static_cast<int>(cast.size() / 50));  // > 2 %
}

INSTANTIATE_TEST_SUITE_P(AllScenes, DepthRendererTest,
                         ::testing::Values(config::EnvConfig::PLAYGROUND, config::EnvConfig::GRASSLAND,
                                           config::EnvConfig::SNOW_MOUNTAIN, config::EnvConfig::FOREST),
                         [](const ::testing::TestParamInfo<config::EnvConfig::Scene>& info) {
                           return config::EnvConfig::Scene_Name(info.param);
                         });

TEST(DepthRendererTest, SameSeedSameImagesBitForBit) {
  config::Config c = SceneConfig(config::EnvConfig::FOREST);
  c.mutable_camera()->set_noise_stddev(0.05f);
  std::vector<std::vector<float>> runs;
  for (int run = 0; run < 2; ++run) {
    const config::Config cfg = c;
    auto env =
        env::SwarmEnv::Create(cfg, 3, [](const obs::CameraModel& m) -> Expected<std::unique_ptr<env::DepthCameras>> {
          CFSNAV_ASSIGN_OR_RETURN(auto egl, EglDepthCameras::Create(m, 8));
          return std::unique_ptr<env::DepthCameras>(std::move(egl));
        });
    ASSERT_TRUE(env.ok()) << env.status().message();
    ASSERT_TRUE((*env)->Reset(9).ok());
    std::vector<float> actions(24, 0.3f);
    for (int s = 0; s < 5; ++s) ASSERT_TRUE((*env)->Step(actions).ok());
    runs.push_back((*env)->frames());
  }
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(DepthRendererTest, RefusesMoreCamerasThanItWasBuiltFor) {
  obs::CameraModel model = obs::CameraModel::FromConfig(config::CameraConfig());
  model.width = model.height = 16;
  auto egl = EglDepthCameras::Create(model, 2);
  ASSERT_TRUE(egl.ok()) << egl.status().message();
  const std::vector<env::CameraPose> poses(3);
  const std::vector<Eigen::Vector3d> positions(3, Eigen::Vector3d::Zero());
  const std::vector<char> visible(3, 1);
  std::vector<float> out(3 * 256);
  EXPECT_EQ((*egl)->Render({poses, positions, visible, 0.25}, out).code(), StatusCode::kInvalidArgument);
}

TEST(MeshesTest, UnitMeshesAreTrianglesOfTheUnitShape) {
  for (int k = 0; k < 12; ++k) {
    const auto kind = static_cast<env::PrimitiveKind>(k % 6);
    const auto mesh = UnitMesh(kind, static_cast<Detail>(k / 6));
    ASSERT_FALSE(mesh.empty());
    ASSERT_EQ(mesh.size() % 9, 0u);
    // The prism's cross-section is centred on its centroid: its corners lie at 1 / sqrt(3).
    // Curved shapes' vertices lie up to 2.7 % outside their radius (meshes.h).
    const float bound = kind == env::PrimitiveKind::kTriangularPrism ? 0.5774f : 0.5f * 1.028f;
    for (float x : mesh) EXPECT_LE(std::abs(x), bound);
  }
}

}  // namespace
}  // namespace cfsnav::actor::env::render
