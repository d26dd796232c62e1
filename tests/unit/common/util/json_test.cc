#include "common/util/json.h"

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

}  // namespace
}  // namespace cfsnav
