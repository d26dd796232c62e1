#include "common/nn/adam.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::nn {
namespace {

TEST(AdamTest, FirstStepMovesEachWeightByLearningRate) {
  Parameter p("p", 1, 3);
  p.value << 1, 2, 3;
  p.grad << 0.5f, -2, 1e-3f;
  Adam adam({&p}, {.lr = 0.1f});
  adam.Step();
  // With bias correction the first step is lr * g / |g| (up to eps).
  EXPECT_NEAR(p.value(0, 0), 0.9f, 1e-5f);
  EXPECT_NEAR(p.value(0, 1), 2.1f, 1e-5f);
  EXPECT_NEAR(p.value(0, 2), 2.9f, 1e-4f);
  EXPECT_EQ(adam.steps(), 1);
}

TEST(AdamTest, MatchesTheTorchRecurrenceOverSeveralSteps) {
  Parameter p("p", 1, 1);
  p.value << 1.0f;
  Adam adam({&p}, {.lr = 0.01f, .beta1 = 0.9f, .beta2 = 0.999f, .eps = 1e-8f, .weight_decay = 0.1f});
  double w = 1.0, m = 0, v = 0;
  for (int t = 1; t <= 5; ++t) {
    const double g = 2.0 * w;  // gradient of w^2
    p.grad << static_cast<float>(g);
    adam.Step();
    const double gd = g + 0.1 * w;  // L2 weight decay folded in, as torch.optim.Adam
    m = 0.9 * m + 0.1 * gd;
    v = 0.999 * v + 0.001 * gd * gd;
    const double mhat = m / (1 - std::pow(0.9, t)), vhat = v / (1 - std::pow(0.999, t));
    w -= 0.01 * mhat / (std::sqrt(vhat) + 1e-8);
    EXPECT_NEAR(p.value(0, 0), w, 1e-5) << "step " << t;
  }
}

TEST(AdamTest, DecoupledWeightDecayShrinksWithoutGradient) {
  Parameter p("p", 1, 1);
  p.value << 2.0f;
  p.grad << 0.0f;
  Adam adam({&p}, {.lr = 0.1f, .weight_decay = 0.5f, .decoupled_weight_decay = true});
  adam.Step();
  EXPECT_NEAR(p.value(0, 0), 2.0f * (1 - 0.05f), 1e-6f);
}

}  // namespace
}  // namespace cfsnav::nn
