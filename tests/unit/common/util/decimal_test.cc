#include "common/util/json.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

TEST(JsonQuoteTest, QuotesAndEscapesWhatJsonRequires) {
  EXPECT_EQ(JsonQuote(""), "\"\"");
  EXPECT_EQ(JsonQuote("runs/cfs ckpt-1.pb"), "\"runs/cfs ckpt-1.pb\"");
  EXPECT_EQ(JsonQuote("say \"hi\" \\ bye"), "\"say \\\"hi\\\" \\\\ bye\"");
  EXPECT_EQ(JsonQuote("a\nb\tc\x01"), "\"a\\u000ab\\u0009c\\u0001\"");
  EXPECT_EQ(JsonQuote("h\xc3\xb6he"), "\"h\xc3\xb6he\"");  // UTF-8 passes through
}

TEST(JsonNumberTest, ShortestTextThatReadsBackExactly) {
  EXPECT_EQ(JsonNumber(0.5), "0.5");
  EXPECT_EQ(JsonNumber(3), "3");
  EXPECT_EQ(JsonNumber(0.1 + 0.2), "0.30000000000000004");
  for (const double v : {1.0 / 3.0, 2.0 / 7.0 * 1e-9, -1234.5678e10}) EXPECT_EQ(std::stod(JsonNumber(v)), v);
  EXPECT_EQ(JsonNumber(std::nan("")), "null");
  EXPECT_EQ(JsonNumber(-INFINITY), "null");
}

}  // namespace
}  // namespace cfsnav
