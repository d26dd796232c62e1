#include "learner/http/access_token.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/config/config_text.h"

namespace cfsnav::learner::http {
namespace {

namespace fs = std::filesystem;

class AccessTokenTest : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = fs::temp_directory_path() / ("cfsnav_token_" + std::to_string(::getpid()));
    config_.set_access_token_file(file_.string());
  }
  void TearDown() override { fs::remove(file_); }
  void Write(const std::string& text) { std::ofstream(file_, std::ios::binary) << text; }
  std::string Error() {
    auto t = ResolveAccessToken(config_);
    return t.ok() ? "OK: " + *t : t.status().message();
  }
  fs::path file_;
  config::DashboardConfig config_;
};

TEST_F(AccessTokenTest, ComesFromTheFileWithoutItsLineEnd) {
  Write("s3cret-Token_1\n");
  EXPECT_EQ(Error(), "OK: s3cret-Token_1");
  Write("crlf\r\n");
  EXPECT_EQ(Error(), "OK: crlf");
  config_.clear_access_token_file();
  config_.set_access_token("inline");
  EXPECT_EQ(Error(), "OK: inline");
  config_.clear_access_token();
  EXPECT_EQ(Error(), "OK: ");  // none: an open dashboard (on loopback only, Validate sees to it)
}

TEST_F(AccessTokenTest, RefusesAMissingEmptyLongOrUnsafeTokenNamingTheField) {
  const std::string field = "dashboard.access_token_file = \"" + file_.string() + "\"";
  EXPECT_EQ(Error(), field + ": cannot be read");
  Write("\n");
  EXPECT_EQ(Error(), field + ": holds no token");
  Write(std::string(kMaxTokenLength + 1, 'a'));
  EXPECT_EQ(Error(), field + ": a token longer than 1024 characters");
  Write(std::string(100000, 'a'));  // read no further than a token and its line end can be
  EXPECT_EQ(Error(), field + ": a token longer than 1024 characters");
  Write("two words\n");
  EXPECT_EQ(Error(), field +
                         ": character 3 of the token (code 32) is not printable ASCII without space, '\"', ',', ';' "
                         "or '\\'");
  Write("a;b");
  EXPECT_NE(Error().find("character 1 of the token (code 59)"), std::string::npos);
  config_.clear_access_token_file();
  config_.set_access_token(kRedactedSecret);
  EXPECT_EQ(Error(),
            "dashboard.access_token = \"<redacted>\": a config copied from a run directory or checkpoint, whose "
            "token was redacted; give the token (dashboard.access_token_file)");
}

TEST(PresentedTokenTest, ABearerHeaderOrTheCookieNothingElse) {
  EXPECT_EQ(PresentedToken("Bearer abc", ""), "abc");
  EXPECT_EQ(PresentedToken("Bearer abc", "cfsnav_token=xyz"), "abc");
  EXPECT_EQ(PresentedToken("", "cfsnav_token=xyz"), "xyz");
  EXPECT_EQ(PresentedToken("", "a=1; cfsnav_token=xyz; b=2"), "xyz");
  EXPECT_EQ(PresentedToken("", "a=1;cfsnav_token=xyz"), "xyz");
  EXPECT_EQ(PresentedToken("", "my_cfsnav_token=xyz"), "");
  EXPECT_EQ(PresentedToken("Basic abc", "a=1"), "");
  EXPECT_EQ(PresentedToken("", ""), "");
}

TEST(TokenMatchesTest, EqualOnlyWhenEveryByteIs) {
  EXPECT_TRUE(TokenMatches("s3cret", "s3cret"));
  EXPECT_FALSE(TokenMatches("s3creT", "s3cret"));
  EXPECT_FALSE(TokenMatches("s3cre", "s3cret"));
  EXPECT_FALSE(TokenMatches("", "s3cret"));
  EXPECT_FALSE(TokenMatches(std::string_view("s3cret\0x", 8), "s3cret"));
  EXPECT_EQ(SignInCookie("t"), "cfsnav_token=t; Path=/; HttpOnly; SameSite=Strict");
}

}  // namespace
}  // namespace cfsnav::learner::http
