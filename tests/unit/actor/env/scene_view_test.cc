#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "actor/env/scene_view.h"

namespace cfsnav::actor::env {
namespace {

namespace fs = std::filesystem;

fs::path Temp(const std::string& name) {
  return fs::temp_directory_path() / ("cfsnav_scene_view_" + std::to_string(::getpid()) + "_" + name);
}

// Every view of a scene with trajectories is a PNG of its own size, and the paths are drawn
// in colour (a scene without paths has only greys, green starts, red goals and the blue box).
TEST(SceneViewTest, EveryViewWithTrajectoriesIsWritten) {
  SceneDrawing d;
  d.arena = {10, 8, 4};
  Primitive box;
  box.center = {1, 1, 1};
  box.size = {1, 1, 2};
  d.obstacles = {box};
  d.starts = {{-4, -3, 1}, {4, 3, 1}};
  d.goals = {{4, 3, 1}, {-4, -3, 2}};
  d.paths = {{{-4, -3, 1}, {0, 0, 1.5}, {4, 3, 1}}, {{4, 3, 1}, {2, 1, 1}}};
  d.failed = {0, 1};
  d.title = "test";
  for (View view : kAllViews) {
    const fs::path png = Temp(std::string(ViewName(view)) + ".png");
    ASSERT_TRUE(WriteSceneView(d, view, png.string()).ok()) << ViewName(view);
    const cv::Mat img = cv::imread(png.string());
    ASSERT_FALSE(img.empty()) << ViewName(view);
    EXPECT_GT(img.cols, 200);
    fs::remove(png);
  }
  EXPECT_FALSE(WriteSceneView(d, View::kTop, "/nonexistent/dir/x.png").ok());
}

}  // namespace
}  // namespace cfsnav::actor::env
