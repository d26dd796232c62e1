#include "common/dds/security.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace cfsnav::dds {
namespace {

namespace fs = std::filesystem;

class SecurityPropertiesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cfsnav_security_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    for (const char* f :
         {"ca.pem", "governance.p7s", "learner/cert.pem", "learner/key.pem", "learner/permissions.p7s"}) {
      fs::create_directories((dir_ / f).parent_path());
      std::ofstream(dir_ / f) << "x";
    }
    security_.set_enabled(true);
    security_.set_certs_dir(dir_.string());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Value(const Properties& p, const std::string& name) {
    for (const auto& [n, v] : p) {
      if (n == name) return v;
    }
    return "<absent>";
  }
  fs::path dir_;
  config::SecurityConfig security_;
};

TEST_F(SecurityPropertiesTest, OffGivesNoProperties) {
  security_.set_enabled(false);
  auto p = SecurityProperties(security_, "learner");
  ASSERT_TRUE(p.ok());
  EXPECT_TRUE(p->empty());
}

TEST_F(SecurityPropertiesTest, TheRoleIdentityPicksItsFilesFromTheCertsDirectory) {
  auto p = SecurityProperties(security_, "learner");
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(Value(*p, "dds.sec.auth.identity_ca"), "file:" + (dir_ / "ca.pem").string());
  EXPECT_EQ(Value(*p, "dds.sec.auth.identity_certificate"), "file:" + (dir_ / "learner/cert.pem").string());
  EXPECT_EQ(Value(*p, "dds.sec.access.permissions"), "file:" + (dir_ / "learner/permissions.p7s").string());
  EXPECT_EQ(Value(*p, "dds.sec.crypto.library.init"), "init_crypto");
  EXPECT_EQ(Value(*p, "dds.sec.auth.library.path"),
            std::string(DefaultSecurityPluginDir()) + "/libdds_security_auth.so");
}

TEST_F(SecurityPropertiesTest, AMissingFileIsAnErrorNamingTheFieldAndThePath) {
  auto p = SecurityProperties(security_, "actor-3");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(p.status().message().find("transport.security.identity_certificate = \"" +
                                      (dir_ / "actor-3/cert.pem").string() + "\": no such file"),
            std::string::npos)
      << p.status().message();
}

TEST_F(SecurityPropertiesTest, AGivenPathHasItsIdentityPlaceholderReplaced) {
  security_.set_identity("learner");
  security_.set_private_key((dir_ / "{identity}" / "key.pem").string());
  auto p = SecurityProperties(security_, "actor-0");
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(Value(*p, "dds.sec.auth.private_key"), "file:" + (dir_ / "learner/key.pem").string());
}

TEST_F(SecurityPropertiesTest, APluginDirectoryWithoutThePluginsIsRefused) {
  security_.set_plugin_dir(dir_.string());
  auto p = SecurityProperties(security_, "learner");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("transport.security.plugin_dir = \"" + dir_.string() +
                                      "\": no libdds_security_auth.so"),
            std::string::npos)
      << p.status().message();
}

}  // namespace
}  // namespace cfsnav::dds
