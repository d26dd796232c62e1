// cfsnav-study end to end on configs/study/smoke.pbtxt: 2 methods x 2 seeds trained on real
// local clusters (cfsnav-launch, DDS on loopback, validation during training), evaluated on
// their best checkpoints, aggregated into tables and plots; a rerun trains and evaluates
// nothing again; Ctrl-C stops it; bad input is one line and exit 2; the studies kept in
// docs/data regenerate their tables.
#include <csignal>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/support/processes.h"

namespace cfsnav::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

int Study(const fs::path& out, const std::vector<std::string>& extra, const fs::path& log) {
  std::vector<std::string> args = {"--study",       "configs/study/smoke.pbtxt",     "--out-dir", out.string(),
                                   "--domain-base", std::to_string(TestDomainId(41))};
  args.insert(args.end(), extra.begin(), extra.end());
  const pid_t pid = Spawn("cfsnav-study", args, log);
  return pid < 0 ? -3 : WaitExit(pid, 900s);
}

// The smoke study with `from` replaced by `to`.
std::string SmokeWith(const std::string& from, const std::string& to) {
  std::string text = ReadFile("configs/study/smoke.pbtxt");
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(CfsnavStudyTest, TheSmokeStudyRunsEndToEndAndAResumeRedoesNothing) {
  const fs::path dir = FreshTempDir("cfsnav_study_");
  const fs::path out = dir / "smoke";
  ASSERT_EQ(Study(out, {}, dir / "first.log"), 0) << ReadFile(dir / "first.log");
  const std::string first = ReadFile(dir / "first.log");
  EXPECT_NE(first.find("0 of 4 trainings finished, 4 to run, 2 at a time"), std::string::npos) << first;
  EXPECT_NE(first.find("ETA"), std::string::npos) << first;
  for (const char* method : {"CFS", "SAC+RAE"}) {
    for (int seed : {1, 2}) {
      const fs::path run = out / "runs" / method / ("seed" + std::to_string(seed));
      EXPECT_TRUE(fs::exists(run / "checkpoints" / "ckpt-000000000300.pb")) << run;
      EXPECT_TRUE(fs::exists(run / "checkpoints" / "best.pb")) << run;
      EXPECT_NE(ReadFile(run / "eval.jsonl").find("\"update\":300"), std::string::npos) << ReadFile(run / "eval.jsonl");
      EXPECT_NE(ReadFile(out / "eval" / method / ("seed" + std::to_string(seed) + ".pbtxt")).find("best.pb"),
                std::string::npos);
    }
  }
  const std::string md = ReadFile(out / "study.md");
  EXPECT_NE(md.find("| Playground | CFS | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Forest | SAC+RAE | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Playground | CFS - SAC+RAE | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| too few seeds |"), std::string::npos) << "2 seeds give no verdict\n" << md;
  EXPECT_EQ(md.find("| ahead |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 94.1 | 80.3 |"), std::string::npos) << "the paper's CFS playground row\n" << md;
  const std::string json = ReadFile(out / "study.json");
  EXPECT_NE(json.find("\"success_difference\":{\"paired\":"), std::string::npos) << json;
  EXPECT_NE(json.find("\"interval\":\"logit-t\""), std::string::npos) << json;
  EXPECT_EQ(Count(json, "\"checkpoint\":"), 4) << json;
  EXPECT_EQ(Count(ReadFile(out / "study.csv"), "\n"), 1 + 2 * 2) << ReadFile(out / "study.csv");
  EXPECT_GT(fs::file_size(out / "curves.png"), 1000u);
  EXPECT_GT(fs::file_size(out / "bars.png"), 1000u);

  // A rerun: every training finished, every evaluation kept; the same tables.
  ASSERT_EQ(Study(out, {}, dir / "again.log"), 0) << ReadFile(dir / "again.log");
  const std::string again = ReadFile(dir / "again.log");
  EXPECT_NE(again.find("4 of 4 trainings finished, 0 to run"), std::string::npos) << again;
  EXPECT_EQ(Count(again, "evaluated before"), 4) << again;
  EXPECT_EQ(ReadFile(out / "study.md"), md);

  // --power prints the seeds needed and writes nothing.
  ASSERT_EQ(Study(out, {"--power"}, dir / "power.log"), 0) << ReadFile(dir / "power.log");
  EXPECT_NE(ReadFile(dir / "power.log").find("## Seeds needed"), std::string::npos) << ReadFile(dir / "power.log");
  EXPECT_EQ(ReadFile(out / "study.md"), md);

  // A copy of the study file and the kept results alone (as docs/data keeps studies): the same
  // comparison tables, without the runs' time to 90 %.
  const fs::path copy = dir / "copy";
  fs::create_directories(copy);
  fs::copy(out / "study.pbtxt", copy / "study.pbtxt");
  fs::copy(out / "eval", copy / "eval", fs::copy_options::recursive);
  ASSERT_EQ(Study(copy, {"--results-only"}, dir / "copy.log"), 0) << ReadFile(dir / "copy.log");
  const std::string copied = ReadFile(copy / "study.md");
  const std::string tables = md.substr(0, md.find("\n## Time to 90 %"));
  EXPECT_EQ(copied.substr(0, tables.size()), tables);
  EXPECT_NE(copied.find("No run logs"), std::string::npos) << copied;
  EXPECT_EQ(ReadFile(copy / "study.json"), ReadFile(out / "study.json"));

  // Another study's directory is refused, and nothing in it changes.
  const fs::path other = dir / "other.pbtxt";
  std::ofstream(other) << SmokeWith("name: \"smoke\"", "name: \"other\"");
  const pid_t pid = Spawn("cfsnav-study", {"--study", other.string(), "--out-dir", out.string()}, dir / "other.log");
  EXPECT_EQ(WaitExit(pid, 60s), 2) << ReadFile(dir / "other.log");
  EXPECT_NE(ReadFile(dir / "other.log").find("holds the runs of another study (\"smoke\""), std::string::npos)
      << ReadFile(dir / "other.log");
  EXPECT_EQ(ReadFile(out / "study.md"), md);
  fs::remove_all(dir);
}

// The studies docs/results.md re-reports are kept in docs/data as their results alone: each,
// copied elsewhere (the links to the level-pairs results followed), writes again the study.md,
// study.json and answers.md that are committed beside it, so the tables in docs are regenerated,
// not typed.
TEST(CfsnavStudyTest, TheStudiesKeptInDocsRegenerateTheirTables) {
  const fs::path dir = FreshTempDir("cfsnav_study_docs_");
  for (const char* name :
       {"level_pairs", "quickstart", "level_pairs_vs_cfs", "quickstart_10_seeds", "table3", "table3_action_space",
        "table3_trained", "table3_profile_long", "table3_paper", "table3_disc_trained"}) {
    const fs::path kept = fs::path("docs/data") / name, copy = dir / name;
    fs::create_directories(copy);
    for (const char* part : {"study.pbtxt", "eval", "runs"}) {
      fs::copy(kept / part, copy / part, fs::copy_options::recursive);
    }
    const pid_t pid = Spawn("cfsnav-study",
                            {"--study", (copy / "study.pbtxt").string(), "--out-dir", copy.string(), "--results-only"},
                            dir / (std::string(name) + ".log"));
    ASSERT_EQ(WaitExit(pid, 120s), 0) << ReadFile(dir / (std::string(name) + ".log"));
    EXPECT_EQ(ReadFile(copy / "study.md"), ReadFile(kept / "study.md")) << name;
    EXPECT_EQ(ReadFile(copy / "study.json"), ReadFile(kept / "study.json")) << name;
    EXPECT_EQ(ReadFile(copy / "answers.md"), ReadFile(kept / "answers.md")) << name;
  }
  fs::remove_all(dir);
}

// Ctrl-C while trainings are still pending: the running one is stopped, none is started, and the
// study exits (it used to wait forever for the pending trainings it would not start).
TEST(CfsnavStudyTest, CtrlCStopsTheRunningTrainingAndStartsNoOther) {
  const fs::path dir = FreshTempDir("cfsnav_study_stop_");
  const fs::path out = dir / "smoke", log = dir / "stop.log";
  const pid_t pid = Spawn("cfsnav-study",
                          {"--study", "configs/study/smoke.pbtxt", "--out-dir", out.string(), "--parallel-runs", "1",
                           "--domain-base", std::to_string(TestDomainId(43))},
                          log);
  ASSERT_TRUE(WaitFor([&] { return ReadFile(log).find("training CFS/seed1 (") != std::string::npos; }, 120s))
      << ReadFile(log);
  ::kill(pid, SIGINT);
  const int code = WaitExit(pid, 120s);
  EXPECT_NE(code, -1) << "still running 120 s after Ctrl-C\n" << ReadFile(log);
  EXPECT_NE(code, 0) << ReadFile(log);
  EXPECT_NE(ReadFile(log).find("stopped: rerun the study"), std::string::npos) << ReadFile(log);
  EXPECT_FALSE(fs::exists(out / "runs" / "CFS" / "seed2" / "launch.log")) << ReadFile(log);
  EXPECT_FALSE(fs::exists(out / "runs" / "SAC+RAE")) << ReadFile(log);
  EXPECT_EQ(CountMatching(out.string()), 0) << "a process of the stopped study is left";
  fs::remove_all(dir);
}

// Bad input: one line naming the field and the value, exit 2, before any training starts.
TEST(CfsnavStudyTest, BadInputIsOneLineAndExit2) {
  const fs::path dir = FreshTempDir("cfsnav_study_bad_");
  const std::string extra = "\nmethod { label: \"X\" config: \"configs/quickstart.pbtxt\" ";
  const std::pair<std::string, std::string> cases[] = {
      {SmokeWith("baseline: \"SAC+RAE\"", "baseline: \"SAC\""), "baseline = \"SAC\": an unknown method"},
      {SmokeWith("configs/baseline/quickstart.pbtxt", "configs/nothing.pbtxt"), "configs/nothing.pbtxt"},
      {SmokeWith("\nseeds:", extra + "set: \"sac.batch_size=0\" }\nseeds:"), "sac.batch_size"},
      {SmokeWith("\nseeds:", extra + "paper: \"PPO\" }\nseeds:"), "paper = \"PPO\""},
      {SmokeWith("max_updates: 300", "max_updates: 0"), "max_updates = 0"},
      {SmokeWith("label: \"SAC+RAE\"", "label: \"CFS\""), "\"CFS\": given twice"},
  };
  int k = 0;
  for (const auto& [text, expected] : cases) {
    const fs::path study = dir / ("bad" + std::to_string(k) + ".pbtxt");
    const fs::path log = dir / ("bad" + std::to_string(k++) + ".log");
    std::ofstream(study) << text;
    const pid_t pid = Spawn("cfsnav-study", {"--study", study.string(), "--out-dir", (dir / "out").string()}, log);
    EXPECT_EQ(WaitExit(pid, 60s), 2) << text << ReadFile(log);
    EXPECT_NE(ReadFile(log).find(expected), std::string::npos) << text << ReadFile(log);
    EXPECT_FALSE(fs::exists(dir / "out" / "runs")) << text;
  }
  // A config flag, which a study would ignore (each method names its config), is refused.
  const fs::path study = dir / "smoke.pbtxt", log = dir / "set.log";
  std::ofstream(study) << SmokeWith("", "");
  const pid_t pid = Spawn("cfsnav-study", {"--study", study.string(), "--set", "seed=3"}, log);
  EXPECT_EQ(WaitExit(pid, 60s), 2) << ReadFile(log);
  EXPECT_NE(ReadFile(log).find("--set"), std::string::npos) << ReadFile(log);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cfsnav::testing
