#include "common/obs/action_command.h"

#include <gtest/gtest.h>

namespace cfsnav::obs {
namespace {

TEST(ActionCommandTest, ActionsMapOntoTheConfiguredRanges) {
  const UavLimits l{0.0, 1.5, 0.5, 0.5, 0.1};
  EXPECT_TRUE(CommandFromAction(l, {-1, -1, -1}).isApprox(Eigen::Vector3d(0, -0.5, -0.5)));
  EXPECT_TRUE(CommandFromAction(l, {1, 1, 1}).isApprox(Eigen::Vector3d(1.5, 0.5, 0.5)));
  EXPECT_TRUE(CommandFromAction(l, {0, 0, 0}).isApprox(Eigen::Vector3d(0.75, 0, 0)));
  EXPECT_TRUE(CommandFromAction(l, {5, -7, 2}).isApprox(Eigen::Vector3d(1.5, -0.5, 0.5)));  // clamped
}

TEST(ActionCommandTest, TheLateralModeScalesTheThirdActionByTheLateralLimit) {
  UavLimits l{0.0, 1.5, 0.5, 0.5, 0.1};
  l.lateral = true;
  l.max_lateral = 0.8;
  EXPECT_TRUE(CommandFromAction(l, {1, 0, -1}).isApprox(Eigen::Vector3d(1.5, 0, -0.8)));
}

// The exported graph's multiply-add is the same map, over the whole action box.
TEST(ActionCommandTest, ScaleAndOffsetGiveTheSameCommand) {
  for (bool lateral : {false, true}) {
    UavLimits l{0.2, 1.7, 0.4, 0.6, 0.1};
    l.lateral = lateral;
    for (double a : {-1.0, -0.3, 0.0, 0.55, 1.0}) {
      const Eigen::Vector3d action(a, -a, 0.5 * a);
      const Eigen::Vector3d affine = action.cwiseProduct(CommandScale(l)) + CommandOffset(l);
      EXPECT_LT((affine - CommandFromAction(l, action)).cwiseAbs().maxCoeff(), 1e-12) << a << " " << lateral;
    }
  }
}

}  // namespace
}  // namespace cfsnav::obs
