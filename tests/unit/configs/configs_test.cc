// The shipped configs: every one loads and validates; every evaluation suite loads and names
// scenarios that exist; each baseline is its CFS config with CFS off (and its own run directory).
#include <filesystem>

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "actor/env/scenario.h"
#include "actor/eval/study.h"
#include "common/config/config_loader.h"
#include "common/config/config_override.h"
#include "common/config/config_validate.h"
#include "eval_suite.pb.h"

namespace cfsnav {
namespace {

namespace fs = std::filesystem;

bool IsSuite(const fs::path& p) { return p.filename().string().ends_with("suite.pbtxt"); }
bool IsStudy(const fs::path& p) { return p.parent_path().filename() == "study" && !IsSuite(p); }
bool IsRealismProfile(const fs::path& p) { return p.parent_path().filename() == "realism"; }

TEST(ConfigsTest, EveryShippedConfigLoadsAndValidates) {
  int seen = 0;
  for (const auto& entry : fs::recursive_directory_iterator("configs")) {
    if (entry.path().extension() != ".pbtxt" || IsSuite(entry.path()) || IsStudy(entry.path()) ||
        IsRealismProfile(entry.path())) {
      continue;
    }
    auto cfg = LoadConfigFile(entry.path().string());
    ASSERT_TRUE(cfg.ok()) << cfg.status().message();
    EXPECT_TRUE(Validate(*cfg).ok()) << entry.path() << ": " << Validate(*cfg).message();
    ++seen;
  }
  EXPECT_GE(seen, 4);
}

// The realism profiles (RealismConfig texts) load and keep the quick start valid, as training
// takes them (--set realism=@FILE) and as a scenario does (realism:NAME).
TEST(ConfigsTest, EveryRealismProfileLoadsAndValidatesOnTheQuickStart) {
  int seen = 0;
  for (const auto& entry : fs::directory_iterator("configs/realism")) {
    auto cfg = LoadConfigFile("configs/quickstart.pbtxt");
    ASSERT_TRUE(cfg.ok());
    ASSERT_TRUE(ApplyOverride("realism=@" + entry.path().string(), &*cfg).ok()) << entry.path();
    EXPECT_TRUE(Validate(*cfg).ok()) << entry.path() << ": " << Validate(*cfg).message();
    config::Config by_name = *cfg;
    ASSERT_TRUE(actor::env::ApplyScenario("forest/realism:" + entry.path().stem().string(), &by_name).ok());
    EXPECT_EQ(by_name.realism().SerializeAsString(), cfg->realism().SerializeAsString());
    ++seen;
  }
  EXPECT_GE(seen, 2);
}

TEST(ConfigsTest, ThePaperSuiteNamesOnlyScenariosThatExist) {
  actor::eval::EvalSuite suite;
  ASSERT_TRUE(LoadTextProtoFile("configs/paper/suite.pbtxt", "suite", &suite).ok());
  EXPECT_EQ(suite.table_size(), 5);
  for (const auto& table : suite.table()) {
    for (const auto& column : table.column()) {
      config::Config cfg;
      EXPECT_TRUE(actor::env::ApplyScenario(column.scenario(), &cfg).ok()) << column.scenario();
    }
  }
}

// Every shipped study loads, its suite names scenarios that exist, and each of its methods'
// configs validates with the study's and the method's overrides.
TEST(ConfigsTest, EveryShippedStudyLoadsWithValidMethodsAndSuite) {
  int seen = 0;
  for (const auto& entry : fs::directory_iterator("configs/study")) {
    if (!IsStudy(entry.path())) continue;
    const auto study = actor::eval::LoadStudy(entry.path().string());
    ASSERT_TRUE(study.ok()) << study.status().message();
    actor::eval::EvalSuite suite;
    const std::string suite_path = study->suite() == "paper" ? "configs/paper/suite.pbtxt" : study->suite();
    ASSERT_TRUE(LoadTextProtoFile(suite_path, "suite", &suite).ok()) << suite_path;
    for (const auto& table : suite.table()) {
      for (const auto& column : table.column()) {
        config::Config cfg;
        EXPECT_TRUE(actor::env::ApplyScenario(column.scenario(), &cfg).ok()) << column.scenario();
      }
    }
    for (const auto& method : study->method()) {
      auto cfg = LoadConfigFile(method.config());
      ASSERT_TRUE(cfg.ok()) << cfg.status().message();
      std::vector<std::string> sets(study->set().begin(), study->set().end());
      sets.insert(sets.end(), method.set().begin(), method.set().end());
      ASSERT_TRUE(ApplyOverrides(sets, &*cfg).ok()) << entry.path();
      EXPECT_TRUE(Validate(*cfg).ok()) << entry.path() << " " << method.label() << ": " << Validate(*cfg).message();
    }
    ++seen;
  }
  EXPECT_GE(seen, 1);
}

TEST(ConfigsTest, EachBaselineIsItsCfsConfigWithCfsOff) {
  int compared = 0;
  for (const auto& entry : fs::directory_iterator("configs/baseline")) {
    const fs::path name = entry.path().filename();
    const fs::path cfs_path =
        fs::exists(fs::path("configs") / name) ? fs::path("configs") / name : fs::path("configs/paper") / name;
    auto baseline = LoadConfigFile(entry.path().string());
    auto cfs = LoadConfigFile(cfs_path.string());
    ASSERT_TRUE(baseline.ok() && cfs.ok()) << entry.path() << " / " << cfs_path;
    EXPECT_FALSE(baseline->network().cfs().enabled()) << entry.path();
    EXPECT_TRUE(cfs->network().cfs().enabled()) << cfs_path;
    EXPECT_NE(baseline->learner().run_dir(), cfs->learner().run_dir()) << "a run directory of its own";
    baseline->mutable_network()->mutable_cfs()->set_enabled(true);
    baseline->mutable_learner()->set_run_dir(cfs->learner().run_dir());
    std::string diff;
    google::protobuf::util::MessageDifferencer differ;
    differ.ReportDifferencesToString(&diff);
    EXPECT_TRUE(differ.Compare(*cfs, *baseline)) << entry.path() << " differs from " << cfs_path << ":\n" << diff;
    ++compared;
  }
  EXPECT_GE(compared, 2);
}

}  // namespace
}  // namespace cfsnav
