#include "common/util/status.h"

#include <memory>

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

Expected<int> ParsePositive(int v) {
  if (v <= 0) return InvalidArgument("v = " + std::to_string(v) + ": must be > 0");
  return v;
}

Status UsesAssignOrReturn(int v, int* out) {
  CFSNAV_ASSIGN_OR_RETURN(*out, ParsePositive(v));
  return Status::Ok();
}

Status UsesReturnIfError(int v) {
  CFSNAV_RETURN_IF_ERROR(ParsePositive(v).status());
  return NotFound("reached the end");
}

TEST(StatusTest, DefaultIsOk) {
  const Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.ToString(), "OK");
}

TEST(StatusTest, ErrorCarriesCodeAndMessage) {
  const Status s = DataLoss("checkpoint-42.pb: CRC mismatch");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_EQ(s.ToString(), "DATA_LOSS: checkpoint-42.pb: CRC mismatch");
}

TEST(StatusTest, WithContextPrefixesAndKeepsTheCode) {
  const Status s = InvalidArgument("bad").WithContext("--set x=1");
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "--set x=1: bad");
  EXPECT_TRUE(Status::Ok().WithContext("ignored").ok());
}

TEST(ExpectedTest, HoldsAValueOrAnError) {
  const auto good = ParsePositive(3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
  EXPECT_TRUE(good.status().ok());
  const auto bad = ParsePositive(0);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "v = 0: must be > 0");
}

TEST(ExpectedTest, HoldsMoveOnlyTypes) {
  Expected<std::unique_ptr<int>> e(std::make_unique<int>(5));
  std::unique_ptr<int> p = std::move(e).value();
  EXPECT_EQ(*p, 5);
}

TEST(StatusMacrosTest, AssignOrReturnPropagatesTheError) {
  int out = 0;
  EXPECT_TRUE(UsesAssignOrReturn(4, &out).ok());
  EXPECT_EQ(out, 4);
  EXPECT_EQ(UsesAssignOrReturn(-1, &out).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(out, 4);
}

TEST(StatusMacrosTest, ReturnIfErrorStopsAtTheFirstError) {
  EXPECT_EQ(UsesReturnIfError(-1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(UsesReturnIfError(1).code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace cfsnav
