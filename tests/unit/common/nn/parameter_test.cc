#include "common/nn/parameter.h"

#include <gtest/gtest.h>

namespace cfsnav::nn {
namespace {

TEST(ParameterTest, FlattenAndLoadRoundTrip) {
  Parameter a("a", 2, 3), b("b", 1, 4);
  a.value.setRandom();
  b.value.setRandom();
  std::vector<float> flat;
  FlattenValues({&a, &b}, &flat);
  ASSERT_EQ(flat.size(), 10u);
  Parameter a2("a", 2, 3), b2("b", 1, 4);
  ASSERT_TRUE(LoadFlatValues({&a2, &b2}, flat, Fingerprint({&a, &b})).ok());
  EXPECT_EQ(a2.value, a.value);
  EXPECT_EQ(b2.value, b.value);
}

TEST(ParameterTest, FingerprintDependsOnNamesAndShapes) {
  Parameter a("a", 2, 3), b("b", 1, 4), a_wide("a", 3, 2), c("c", 1, 4);
  const uint64_t base = Fingerprint({&a, &b});
  EXPECT_NE(base, Fingerprint({&a_wide, &b}));
  EXPECT_NE(base, Fingerprint({&a, &c}));
  EXPECT_NE(base, Fingerprint({&b, &a}));
  a.value.setRandom();
  EXPECT_EQ(base, Fingerprint({&a, &b}));
}

TEST(ParameterTest, MismatchedArchitectureIsRefusedAndNothingChanges) {
  Parameter a("a", 2, 3);
  a.value.setConstant(7);
  const std::vector<float> flat(6, 1.0f);
  const Status s = LoadFlatValues({&a}, flat, 0x1234);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("fingerprint 1234 does not match"), std::string::npos) << s.message();
  EXPECT_EQ(a.value(0, 0), 7);
  const std::vector<float> short_flat(5, 1.0f);
  EXPECT_FALSE(LoadFlatValues({&a}, short_flat, Fingerprint({&a})).ok());
  EXPECT_EQ(a.value(0, 0), 7);
}

TEST(ParameterTest, SoftUpdateInterpolates) {
  Parameter s("p", 1, 2), t("p", 1, 2);
  s.value << 1, 1;
  t.value << 0, 2;
  SoftUpdate({&s}, {&t}, 0.25f);
  EXPECT_FLOAT_EQ(t.value(0, 0), 0.25f);
  EXPECT_FLOAT_EQ(t.value(0, 1), 1.75f);
}

TEST(ParameterTest, SoftUpdateIntoAFlatCopyInterpolatesInFlattenOrder) {
  Parameter a("a", 1, 2), b("b", 1, 1);
  a.value << 1, 1;
  b.value << 4;
  std::vector<float> flat = {0, 2, 0};
  SoftUpdate({&a, &b}, flat, 0.25f);
  EXPECT_FLOAT_EQ(flat[0], 0.25f);
  EXPECT_FLOAT_EQ(flat[1], 1.75f);
  EXPECT_FLOAT_EQ(flat[2], 1.0f);
}

TEST(ParameterTest, GradNormIsOverAllTensorsAndScaleGradsScalesEach) {
  Parameter a("a", 1, 2), b("b", 2, 1);
  a.grad << 3, 0;
  b.grad << 0, 4;
  EXPECT_DOUBLE_EQ(GradNorm({&a, &b}), 5.0);
  ScaleGrads({&a, &b}, 0.5f);
  EXPECT_FLOAT_EQ(a.grad(0, 0), 1.5f);
  EXPECT_FLOAT_EQ(b.grad(1, 0), 2.0f);
  EXPECT_EQ(a.value(0, 0), 0);  // values untouched
}

}  // namespace
}  // namespace cfsnav::nn
