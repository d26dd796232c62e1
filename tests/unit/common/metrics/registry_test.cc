#include "common/metrics/registry.h"

#include <thread>

#include <gtest/gtest.h>

namespace cfsnav::metrics {
namespace {

TEST(RegistryTest, TextFormatWithLabelsAndHistograms) {
  Registry r;
  r.GetCounter("cfsnav_things_total", "Things.")->Inc(3);
  EXPECT_EQ(r.GetCounter("cfsnav_things_total", "Things."), r.GetCounter("cfsnav_things_total", "Things."));
  r.GetGauge("cfsnav_level", "A level.", {{"actor", "2"}, {"host", "a\"b"}})->Set(1.5);
  Histogram* h = r.GetHistogram("cfsnav_seconds", "Durations.", {0.1, 1});
  h->Observe(0.05);
  h->Observe(0.5);
  h->Observe(5);
  const std::string text = r.Text();
  EXPECT_NE(
      text.find("# HELP cfsnav_things_total Things.\n# TYPE cfsnav_things_total counter\ncfsnav_things_total 3\n"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("cfsnav_level{actor=\"2\",host=\"a\\\"b\"} 1.5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("cfsnav_seconds_bucket{le=\"0.10000000000000001\"} 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("cfsnav_seconds_bucket{le=\"1\"} 2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("cfsnav_seconds_bucket{le=\"+Inf\"} 3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("cfsnav_seconds_count 3\n"), std::string::npos) << text;
  r.Remove("cfsnav_level", {{"actor", "2"}, {"host", "a\"b"}});
  EXPECT_EQ(r.Text().find("cfsnav_level"), std::string::npos);
}

TEST(RegistryTest, SetTotalNeverLowersACounter) {
  Registry r;
  Counter* c = r.GetCounter("c_total", "c");
  c->SetTotal(10);
  c->SetTotal(4);
  EXPECT_EQ(c->value(), 10u);
}

// Hot-path updates from several threads while another scrapes: nothing lost.
TEST(RegistryTest, ConcurrentUpdatesAndScrapes) {
  Registry r;
  Counter* c = r.GetCounter("c_total", "c");
  Gauge* g = r.GetGauge("g", "g");
  Histogram* h = r.GetHistogram("h", "h", {1});
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 10000; ++i) {
        c->Inc();
        g->Add(1);
        h->Observe(0.5);
      }
    });
  }
  std::thread scraper([&] {
    for (int i = 0; i < 50; ++i) (void)r.Text();
  });
  for (auto& t : threads) t.join();
  scraper.join();
  EXPECT_EQ(c->value(), 40000u);
  EXPECT_EQ(g->value(), 40000.0);
  EXPECT_EQ(h->CumulativeCounts().back(), 40000u);
  EXPECT_EQ(h->sum(), 20000.0);
}

}  // namespace
}  // namespace cfsnav::metrics
