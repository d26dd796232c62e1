#include "actor/eval/study_report.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "tests/support/study_results.h"

namespace cfsnav::actor::eval {
namespace {

using cfsnav::testing::Result;
using cfsnav::testing::Scenarios;
using cfsnav::testing::TwoMethods;

TEST(StudyReportTest, TheReportNamesEveryIntervalAndTest) {
  Study study = TwoMethods({1, 2, 3, 4, 5});
  study.mutable_statistics()->set_pairing(StudyStatistics::UNPAIRED);
  const EvalSuite suite = Scenarios({"playground", "forest"});
  std::vector<StudyRunResult> results;
  for (uint64_t s = 1; s <= 5; ++s) {
    results.push_back(Result("CFS", s, {{"playground", 0.9}, {"forest", s == 2 ? 0.25 : 0.85}}));
    results.push_back(Result("SAC+RAE", s, {{"playground", 0.9}, {"forest", 0.8 + 0.01 * s}}));
  }
  const auto a = Aggregate(study, suite, results);
  ASSERT_TRUE(a.ok());
  const std::string md = ReportMarkdown(study, suite, *a);
  for (const char* text : {"logit-t", "permutation", "Benjamini-Hochberg", "Seeds that fail", "1 of 5", "Seeds needed",
                           "welch-t", "0.10 false verdicts"}) {
    EXPECT_NE(md.find(text), std::string::npos) << text << "\n" << md;
  }
  const std::string json = ReportJson(study, results, *a);
  EXPECT_NE(json.find("\"interval\":\"logit-t\""), std::string::npos);
  EXPECT_NE(json.find("\"verdict\":"), std::string::npos);
  EXPECT_EQ(json.find("nan"), std::string::npos);  // NaN is written as null
  const std::string csv = ReportCsv(*a);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);  // header + 2 scenarios x 2 methods
}

}  // namespace
}  // namespace cfsnav::actor::eval
