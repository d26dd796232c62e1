// The cfsnav-config binary as a user meets it: exit codes and the one error line on stderr.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace {

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

Result RunConfigTool(const std::string& args) {
  const std::string cmd = std::string(CFSNAV_BIN_DIR) + "/cfsnav-config " + args + " 2>&1";
  Result r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) r.output += buf.data();
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path =
      std::filesystem::temp_directory_path() / ("cfsnav_cfgtest_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(CfsnavConfigBinaryTest, ValidFileChecksOk) {
  const Result r = RunConfigTool("check configs/quickstart.pbtxt");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(CfsnavConfigBinaryTest, EachKindOfErrorIsOneLineAndExit2) {
  const std::string unknown = WriteTemp("unknown.pbtxt", "env {\n  num_uav: 3\n}\n");
  const std::string type = WriteTemp("type.pbtxt", "env {\n  num_uavs: 2.5\n}\n");
  const std::string range = WriteTemp("range.pbtxt", "env {\n  num_uavs: 0\n}\n");
  const std::string missing_base = WriteTemp("missing_base.pbtxt", "base: \"no_such.pbtxt\"\n");
  const std::string cycle_a =
      WriteTemp("cycle_a.pbtxt", "base: \"cfsnav_cfgtest_" + std::to_string(::getpid()) + "_cycle_b.pbtxt\"\n");
  const std::string cycle_b =
      WriteTemp("cycle_b.pbtxt", "base: \"cfsnav_cfgtest_" + std::to_string(::getpid()) + "_cycle_a.pbtxt\"\n");
  const std::pair<std::string, std::string> cases[] = {
      {"check " + unknown, unknown + ":2:3: unknown field \"num_uav\" in EnvConfig\n"},
      {"check " + type, type + ":2:13: num_uavs: expected integer, got: 2.5\n"},
      {"check " + range, "env.num_uavs = 0: must be in [1, 64]\n"},
      {"check configs/quickstart.pbtxt --set env.num_uavs=100", "env.num_uavs = 100: must be in [1, 64]\n"},
      {"check configs/quickstart.pbtxt --set env.numuavs=1",
       "--set env.numuavs=1: unknown field \"numuavs\" in EnvConfig\n"},
      {"check /nonexistent.pbtxt", "/nonexistent.pbtxt: cannot open config file\n"},
      {"check configs/quickstart.pbtxt --bogus", "unknown flag --bogus (see --help)\n"},
      {"print " + missing_base, missing_base + ": base = \"no_such.pbtxt\": no such file (" +
                                    (std::filesystem::path(missing_base).parent_path() / "no_such.pbtxt").string() +
                                    ")\n"},
      {"print " + cycle_a,
       cycle_a + ": base: the bases form a cycle: " + cycle_a + " -> " + cycle_b + " -> " + cycle_a + "\n"},
      {"check configs/quickstart.pbtxt --set base=x.pbtxt",
       "base = \"x.pbtxt\": only a config file names a base, resolved when it is read\n"},
  };
  for (const auto& [args, line] : cases) {
    const Result r = RunConfigTool(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.output, line) << args;
  }
  for (const auto& p : {unknown, type, range}) std::filesystem::remove(p);
}

TEST(CfsnavConfigBinaryTest, PrintRoundTripsThroughTheBinary) {
  const Result first = RunConfigTool("print configs/paper/train_playground.pbtxt --set env.scene=FOREST");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string printed = WriteTemp("printed.pbtxt", first.output);
  const Result second = RunConfigTool("print " + printed);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_EQ(second.output, first.output);
  EXPECT_NE(first.output.find("scene: FOREST"), std::string::npos);
  std::filesystem::remove(printed);
}

TEST(CfsnavConfigBinaryTest, UsageErrorsExit2) {
  EXPECT_EQ(RunConfigTool("").exit_code, 2);
  EXPECT_EQ(RunConfigTool("frobnicate configs/quickstart.pbtxt").exit_code, 2);
  EXPECT_EQ(RunConfigTool("--help").exit_code, 0);
}

}  // namespace
