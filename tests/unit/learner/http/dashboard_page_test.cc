#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "common/metrics/episode_outcome.h"
#include "common/metrics/training_keys.h"
#include "learner/http/dashboard_server.h"

namespace cfsnav::learner::http {
namespace {

std::set<std::string> Matches(const std::string& text, const std::string& pattern) {
  std::set<std::string> names;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    names.insert((*it)[1].str());
  }
  return names;
}

TEST(DashboardPageTest, EveryMetricsNameThePageReadsIsOneTheLearnerWrites) {
  const std::string page = DashboardPage();
  const std::vector<std::string> line = metrics::training::LineKeys(), actor = metrics::training::ActorKeys();
  // m and p: a metrics line and the one before; rate("<key>"): a key's rate between them.
  std::set<std::string> read = Matches(page, R"(\b[mp]\.([a-z][a-z0-9_]*))");
  for (const std::string& k : Matches(page, R"re(rate\("([a-z0-9_]+)"\))re")) read.insert(k);
  read.erase("per_actor");
  ASSERT_GT(read.size(), 20u);
  for (const std::string& name : read)
    EXPECT_TRUE(metrics::training::IsListed(name, line)) << "the page reads m." << name;
  // x: one actor's values under per_actor.
  const std::set<std::string> per_actor = Matches(page, R"(\bx\.([a-z][a-z0-9_]*))");
  ASSERT_FALSE(per_actor.empty());
  for (const std::string& name : per_actor)
    EXPECT_TRUE(metrics::training::IsListed(name, actor)) << "the page reads per_actor " << name;
}

TEST(DashboardPageTest, TheEndingsPanelIsDrawnFromTheOneListOfOutcomes) {
  const std::string page = DashboardPage();
  EXPECT_EQ(page.find("/*@CFSNAV_ENDINGS@*/"), std::string::npos);
  for (const metrics::Outcome o : metrics::kEndings) {
    EXPECT_NE(page.find("[\"" + metrics::EndingRateKey(o) + "\",\"" + metrics::OutcomeLabel(o) + "\"]"),
              std::string::npos)
        << metrics::OutcomeName(o);
  }
}

}  // namespace
}  // namespace cfsnav::learner::http
