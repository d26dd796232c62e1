#include "common/metrics/run_layout.h"

#include <gtest/gtest.h>

namespace cfsnav::metrics {
namespace {

TEST(RunLayoutTest, TheSharedFilesOfARunDirectory) {
  EXPECT_EQ(MetricsLogPath("runs/a"), "runs/a/metrics.jsonl");
  EXPECT_EQ(ValidationLogPath("runs/a/"), "runs/a/eval.jsonl");
  EXPECT_EQ(MaskLogPath("runs/a"), "runs/a/cfs_masks.jsonl");
  EXPECT_EQ(RunConfigPath("/abs/run"), "/abs/run/config.pbtxt");
}

}  // namespace
}  // namespace cfsnav::metrics
