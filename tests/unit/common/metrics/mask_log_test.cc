#include "common/metrics/mask_log.h"

#include <gtest/gtest.h>

namespace cfsnav::metrics {
namespace {

TEST(MaskLogTest, ALineHoldsEveryMasksChannelsAndReadsBack) {
  const MaskSnapshot written{1200, {{"latent", {1, 0, 0.25}}, {"hidden1", {0, 1}}}};
  const MetricsRecord record = MaskRecord(written);
  const std::string line = record.ToJson();
  EXPECT_EQ(line, "{\"update\":1200,\"latent.0\":1,\"latent.1\":0,\"latent.2\":0.25,\"hidden1.0\":0,\"hidden1.1\":1}");
  const auto parsed = MetricsRecord::Parse(line);
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  const auto read = MaskSnapshotOf(*parsed);
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(read->update, 1200);
  ASSERT_EQ(read->masks.size(), 2u);
  EXPECT_EQ(read->masks[0].layer, "latent");
  EXPECT_EQ(read->masks[0].value, (std::vector<double>{1, 0, 0.25}));
  EXPECT_EQ(read->masks[1].layer, "hidden1");
  EXPECT_EQ(read->masks[1].value, (std::vector<double>{0, 1}));
  EXPECT_EQ(MaskLogPath("runs/a"), "runs/a/cfs_masks.jsonl");
}

TEST(MaskLogTest, ALineThatIsNotAMaskLineIsRefusedNamingTheField) {
  const auto refused = [](const std::string& line) {
    const auto record = MetricsRecord::Parse(line);
    EXPECT_TRUE(record.ok()) << line;
    const auto snapshot = MaskSnapshotOf(*record);
    EXPECT_EQ(snapshot.status().code(), StatusCode::kInvalidArgument) << line;
    return snapshot.status().message();
  };
  EXPECT_NE(refused("{\"latent.0\":1}").find("update"), std::string::npos);
  EXPECT_NE(refused("{\"update\":1e300,\"latent.0\":1}").find("update"), std::string::npos);
  EXPECT_NE(refused("{\"update\":null,\"latent.0\":1}").find("update"), std::string::npos);
  EXPECT_NE(refused("{\"update\":10,\"latent\":1}").find("\"latent\""), std::string::npos);
  EXPECT_NE(refused("{\"update\":10,\"critic_loss\":1}").find("\"critic_loss\""), std::string::npos);
  EXPECT_NE(refused("{\"update\":10,\"latent.\":1}").find("\"latent.\""), std::string::npos);
  EXPECT_NE(refused("{\"update\":10,\".0\":1}").find("\".0\""), std::string::npos);
  // Channels out of order, or a mask that comes back after another.
  EXPECT_NE(refused("{\"update\":10,\"latent.1\":1}").find("channel 0 was expected"), std::string::npos);
  EXPECT_NE(refused("{\"update\":10,\"latent.0\":1,\"input.0\":1,\"latent.1\":1}").find("comes back after another"),
            std::string::npos);
  EXPECT_NE(refused("{\"update\":10,\"latent.99999999999999999999999\":1}").find("is not <layer>.<channel>"),
            std::string::npos);
}

}  // namespace
}  // namespace cfsnav::metrics
