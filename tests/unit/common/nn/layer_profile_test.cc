#include "common/nn/layer_profile.h"

#include <gtest/gtest.h>

#include "common/nn/linear.h"

namespace cfsnav::nn {
namespace {

TEST(LayerProfileTest, CountsEachLayersPassesOnlyWhileOn) {
  Linear a("a", 4, 3), b("b", 3, 2);
  const Mat x = Mat::Ones(5, 4);
  Mat h, y, dh;
  LayerProfile::Take();
  a.Forward(x, &h);  // off: not counted
  LayerProfile::Enable(true);
  a.Forward(x, &h);
  b.Forward(h, &y);
  b.Backward(h, y, &dh);
  a.Forward(x, &h);
  LayerProfile::Enable(false);
  a.Backward(x, dh, nullptr);  // off again
  const std::vector<LayerProfile::Row> rows = LayerProfile::Take();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].layer, "a");
  EXPECT_EQ(rows[0].calls[LayerProfile::kForward], 2);
  EXPECT_EQ(rows[0].calls[LayerProfile::kBackward], 0);
  EXPECT_EQ(rows[1].layer, "b");
  EXPECT_EQ(rows[1].calls[LayerProfile::kForward], 1);
  EXPECT_EQ(rows[1].calls[LayerProfile::kBackward], 1);
  EXPECT_GT(rows[1].seconds[LayerProfile::kBackward], 0);
  EXPECT_TRUE(LayerProfile::Take().empty());  // taken: cleared
}

}  // namespace
}  // namespace cfsnav::nn
