// The policy leaving the simulator, as a user does it: train the quick start briefly
// (cfsnav-launch on configs/quickstart.pbtxt), export its checkpoint with README's command
// (cfsnav-export --checkpoint RUN --out policy.onnx, and --format raw), record an evaluation's
// observations (cfsnav-eval --record-observations), and check, on at least 1000 of them, that
// OpenCV's DNN module on the ONNX model, the policy library on the raw file and on the run
// directory, and the evaluation's own commands agree to 1e-4; the same for a SAC+RAE twin
// trained in bf16; python3-onnx accepts both models.
// Then the library as a user installs it: `cmake --install`, its example configured and built
// against the prefix alone, run on a recorded episode; it links no DDS, Bullet or EGL. Bad
// input (a corrupt checkpoint, a corrupt raw file, another camera's recording, a NaN depth) is
// one line and exit 2.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "common/obs/observation_record.h"
#include "common/util/atomic_file.h"
#include "flight/policy_runtime.h"
#include "tests/support/onnx_runtimes.h"
#include "tests/support/processes.h"

namespace cfsnav::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Runs `command` through the shell, its output into `log`; the exit code.
int Shell(const std::string& command, const fs::path& log) {
  const int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs build/bin/`binary`; its exit code (the output in `log`).
int RunBinary(const std::string& binary, const std::vector<std::string>& args, const fs::path& log,
              std::chrono::seconds limit = 300s) {
  return WaitExit(Spawn(binary, args, log), limit);
}

std::vector<fs::path> Recordings(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() == ".obs") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A short training of `config` (under configs/) into `run`, with `extra` --set overrides.
void Train(const std::string& config, const fs::path& run, const std::vector<std::string>& extra, std::size_t salt) {
  std::vector<std::string> args = {"--config",      std::string(CFSNAV_SOURCE_DIR) + "/configs/" + config,
                                   "--run-dir",     run.string(),
                                   "--max-updates", "300",
                                   "--set",         "eval.every_updates=0",
                                   "--set",         "dashboard.port=0",
                                   "--set",         "checkpoint.every_updates=100",
                                   "--set",         "transport.domain_id=" + std::to_string(TestDomainId(salt))};
  args.insert(args.end(), extra.begin(), extra.end());
  const fs::path log = run.string() + ".launch.log";
  ASSERT_EQ(RunBinary("cfsnav-launch", args, log, 420s), 0) << ReadFile(log);
}

class ExportAndFlyTest : public ::testing::Test {
 protected:
  // The quick start (CFS, float32), and its SAC+RAE twin trained in bf16; the quick start's
  // exports, and its evaluation's recorded observations.
  static void SetUpTestSuite() {
    dir_ = FreshTempDir("cfsnav_flight_");
    run_ = dir_ / "run";
    sac_rae_bf16_run_ = dir_ / "sac_rae_bf16";
    ASSERT_NO_FATAL_FAILURE(Train("quickstart.pbtxt", run_, {}, 43));
    ASSERT_NO_FATAL_FAILURE(Train("baseline/quickstart.pbtxt", sac_rae_bf16_run_, {"--set", "sac.precision=BF16"}, 47));
    // README's command, on the run directory (its newest checkpoint).
    ASSERT_EQ(RunBinary("cfsnav-export", {"--checkpoint", run_.string(), "--out", (dir_ / "policy.onnx").string()},
                        dir_ / "export.log"),
              0)
        << ReadFile(dir_ / "export.log");
    ASSERT_EQ(RunBinary("cfsnav-export",
                        {"--checkpoint", run_.string(), "--format", "raw", "--out", (dir_ / "policy.raw").string()},
                        dir_ / "export_raw.log"),
              0)
        << ReadFile(dir_ / "export_raw.log");
    ASSERT_EQ(RunBinary("cfsnav-export",
                        {"--checkpoint", sac_rae_bf16_run_.string(), "--out", (dir_ / "sac_rae_bf16.onnx").string()},
                        dir_ / "export_sac_rae.log"),
              0)
        << ReadFile(dir_ / "export_sac_rae.log");
    ASSERT_EQ(RunBinary("cfsnav-eval",
                        {"--checkpoint", run_.string(), "--scenario", "playground", "--episodes", "6",
                         "--record-observations", "6", "--trajectories", "0", "--jobs", "2", "--out",
                         (dir_ / "eval").string()},
                        dir_ / "eval.log"),
              0)
        << ReadFile(dir_ / "eval.log");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void OpenCvTheLibraryAndTheEvaluationAgreeOnAThousandRecordedObservations();
  void TheInstalledLibrarysExampleReplaysARecordedEpisode();
  void ACorruptCheckpointOrABadFlagIsOneLineAndExitTwo();

  static inline fs::path dir_, run_, sac_rae_bf16_run_;
};

void ExportAndFlyTest::OpenCvTheLibraryAndTheEvaluationAgreeOnAThousandRecordedObservations() {
  const std::string exported = ReadFile(dir_ / "export.log");
  EXPECT_NE(exported.find("wrote " + (dir_ / "policy.onnx").string() + " (onnx"), std::string::npos) << exported;
  EXPECT_NE(ReadFile(dir_ / "export_sac_rae.log").find("SAC+RAE (no CFS)"), std::string::npos);
  auto from_run = flight::PolicyRuntime::Open(run_.string());
  ASSERT_TRUE(from_run.ok()) << from_run.status().message();
  auto from_raw = flight::PolicyRuntime::Open((dir_ / "policy.raw").string());
  ASSERT_TRUE(from_raw.ok()) << from_raw.status().message();
  auto sac_rae = flight::PolicyRuntime::Open(sac_rae_bf16_run_.string());
  ASSERT_TRUE(sac_rae.ok()) << sac_rae.status().message();
  cv::dnn::Net net = cv::dnn::readNetFromONNX((dir_ / "policy.onnx").string());
  cv::dnn::Net sac_rae_net = cv::dnn::readNetFromONNX((dir_ / "sac_rae_bf16.onnx").string());
  ASSERT_FALSE(net.empty());
  ASSERT_FALSE(sac_rae_net.empty());
  const flight::ObservationShape shape = (*from_run)->shape();

  int compared = 0;
  double opencv_worst = 0, sac_rae_worst = 0, raw_worst = 0, eval_worst = 0;
  const auto worst = [](double* w, const std::vector<float>& a, const std::vector<float>& b) {
    for (int k = 0; k < 3; ++k) *w = std::max(*w, static_cast<double>(std::abs(a[k] - b[k])));
  };
  for (const fs::path& file : Recordings(dir_ / "eval")) {
    auto recording = obs::ParseRecording(*ReadWholeFile(file.string()), file.string());
    ASSERT_TRUE(recording.ok()) << recording.status().message();
    const obs::RecordingHeader& h = recording->header;
    ASSERT_TRUE(
        (*from_run)->CheckShape({h.frames, h.height, h.width, h.horizontal_fov_deg, h.min_range, h.max_range}).ok());
    for (const obs::RecordedStep& s : recording->steps) {
      const std::vector<float> goal(s.goal.begin(), s.goal.end()), velocity(s.velocity.begin(), s.velocity.end());
      std::vector<float> ours(3), raw(3), ours_sac_rae(3);
      ASSERT_TRUE((*from_run)->Act(1, s.depth_m, goal, velocity, ours).ok());
      ASSERT_TRUE((*from_raw)->Act(1, s.depth_m, goal, velocity, raw).ok());
      ASSERT_TRUE((*sac_rae)->Act(1, s.depth_m, goal, velocity, ours_sac_rae).ok());
      worst(&opencv_worst, OpenCvCommands(net, 1, shape.frames, shape.height, shape.width, s.depth_m, goal, velocity),
            ours);
      worst(&sac_rae_worst,
            OpenCvCommands(sac_rae_net, 1, shape.frames, shape.height, shape.width, s.depth_m, goal, velocity),
            ours_sac_rae);
      worst(&raw_worst, raw, ours);
      worst(&eval_worst, std::vector<float>(s.command.begin(), s.command.end()), ours);
      ++compared;
    }
  }
  std::printf(
      "compared %d recorded observations: worst |OpenCV - cfsnav| %.3g (CFS, float32-trained), %.3g "
      "(SAC+RAE, bf16-trained); |raw - checkpoint| %.3g; |evaluation - library| %.3g\n",
      compared, opencv_worst, sac_rae_worst, raw_worst, eval_worst);
  EXPECT_GE(compared, 1000);
  EXPECT_LE(opencv_worst, 1e-4);
  EXPECT_LE(sac_rae_worst, 1e-4);
  EXPECT_EQ(raw_worst, 0.0);
  EXPECT_LE(eval_worst, 1e-4);

  std::string checked;
  EXPECT_TRUE(PythonOnnxAccepts({(dir_ / "policy.onnx").string(), (dir_ / "sac_rae_bf16.onnx").string()}, &checked))
      << checked;
}

void ExportAndFlyTest::TheInstalledLibrarysExampleReplaysARecordedEpisode() {
  const fs::path prefix = dir_ / "prefix", example = dir_ / "example";
  ASSERT_EQ(Shell("cmake --install '" + std::string(CFSNAV_BUILD_DIR) + "' --prefix '" + prefix.string() + "'",
                  dir_ / "install.log"),
            0)
      << ReadFile(dir_ / "install.log");
  ASSERT_TRUE(fs::exists(prefix / "include/cfsnav/cfsnav_policy.h"));
  ASSERT_EQ(Shell("cmake -S '" + (prefix / "share/cfsnav_policy/example").string() + "' -B '" + example.string() +
                      "' -DCMAKE_PREFIX_PATH='" + prefix.string() + "' && cmake --build '" + example.string() + "'",
                  dir_ / "example_build.log"),
            0)
      << ReadFile(dir_ / "example_build.log");
  fs::path library;
  for (const auto& e : fs::recursive_directory_iterator(prefix)) {
    if (e.path().filename() == "libcfsnav_policy.so") library = e.path();
  }
  ASSERT_FALSE(library.empty());
  ASSERT_EQ(Shell("readelf -d '" + library.string() + "'", dir_ / "needed.log"), 0);
  const std::string needed = ReadFile(dir_ / "needed.log");
  for (const char* absent : {"ddsc", "Bullet", "LinearMath", "EGL", "libGL", "OpenGL", "embree"}) {
    EXPECT_EQ(needed.find(absent), std::string::npos) << absent << " in\n" << needed;
  }

  const fs::path recording = Recordings(dir_ / "eval").front();
  const std::string replay = (example / "cfsnav-replay-episode").string();
  for (const fs::path& policy : {dir_ / "policy.raw", run_}) {
    ASSERT_EQ(Shell("'" + replay + "' '" + policy.string() + "' '" + recording.string() + "'", dir_ / "replay.log"), 0)
        << ReadFile(dir_ / "replay.log");
    const std::string last = LastLine(dir_ / "replay.log");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(last, m,
                                  std::regex("replayed (\\d+) decisions; largest difference from the "
                                             "recorded commands ([0-9.e+-]+)")))
        << last;
    EXPECT_GT(std::stoi(m[1]), 0);
    EXPECT_LE(std::stod(m[2]), 1e-4) << last;
  }

  // Bad input: one line on stderr, exit 2, naming what is wrong.
  const auto refused = [&](const fs::path& policy, const fs::path& rec, const std::string& what) {
    const fs::path log = dir_ / "refused.log";
    // Its stderr alone: the decisions printed before a bad step go to stdout.
    const int status = std::system(
        ("'" + replay + "' '" + policy.string() + "' '" + rec.string() + "' >/dev/null 2>'" + log.string() + "'")
            .c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << ReadFile(log);
    const std::string text = ReadFile(log);
    EXPECT_NE(text.find(what), std::string::npos) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  };
  std::string raw = *ReadWholeFile((dir_ / "policy.raw").string());
  raw[raw.size() / 2] ^= 0x40;
  ASSERT_TRUE(WriteFileAtomically((dir_ / "corrupt.raw").string(), raw).ok());
  refused(dir_ / "corrupt.raw", recording, "CRC mismatch");
  auto parsed = obs::ParseRecording(*ReadWholeFile(recording.string()), recording.string());
  ASSERT_TRUE(parsed.ok());
  obs::Recording other_camera = *parsed;
  other_camera.header.max_range = 10;
  ASSERT_TRUE(WriteFileAtomically((dir_ / "other_camera.obs").string(), obs::RecordingBytes(other_camera)).ok());
  refused(dir_ / "policy.raw", dir_ / "other_camera.obs", "max_range is 10");
  obs::Recording nan_depth = *parsed;
  nan_depth.steps.front().depth_m[3] = std::nanf("");
  ASSERT_TRUE(WriteFileAtomically((dir_ / "nan_depth.obs").string(), obs::RecordingBytes(nan_depth)).ok());
  refused(dir_ / "policy.raw", dir_ / "nan_depth.obs", "depth of UAV 0, element 3");
}

void ExportAndFlyTest::ACorruptCheckpointOrABadFlagIsOneLineAndExitTwo() {
  fs::path newest;
  for (const auto& e : fs::directory_iterator(run_ / "checkpoints")) {
    if (e.path().filename().string().starts_with("ckpt-") && e.path() > newest) newest = e.path();
  }
  ASSERT_FALSE(newest.empty());
  std::string bytes = *ReadWholeFile(newest.string());
  bytes[bytes.size() / 3] ^= 0x20;
  const fs::path corrupt = dir_ / "corrupt.pb";
  ASSERT_TRUE(WriteFileAtomically(corrupt.string(), bytes).ok());
  const auto refused = [&](const std::vector<std::string>& args, const std::string& what) {
    const fs::path log = dir_ / "export_refused.log";
    EXPECT_EQ(RunBinary("cfsnav-export", args, log), 2);
    const std::string text = ReadFile(log);
    EXPECT_NE(text.find(what), std::string::npos) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  };
  refused({"--checkpoint", corrupt.string(), "--out", (dir_ / "x.onnx").string()}, corrupt.string());
  refused({"--checkpoint", run_.string(), "--format", "tflite"}, "--format = \"tflite\"");
  refused({"--checkpoint", run_.string(), "--batch", "-1"}, "--batch");
  refused({"--checkpoint", (dir_ / "nothing").string()}, "no such file or run directory");
  EXPECT_FALSE(fs::exists(dir_ / "x.onnx"));
}

// One case runs the checks in order: ctest runs each case in a process of its own, where each
// would train both runs again.
TEST_F(ExportAndFlyTest, TheQuickStartsPolicyIsExportedCheckedInstalledAndFlown) {
  ASSERT_NO_FATAL_FAILURE(OpenCvTheLibraryAndTheEvaluationAgreeOnAThousandRecordedObservations());
  ASSERT_NO_FATAL_FAILURE(TheInstalledLibrarysExampleReplaysARecordedEpisode());
  ASSERT_NO_FATAL_FAILURE(ACorruptCheckpointOrABadFlagIsOneLineAndExitTwo());
}

}  // namespace
}  // namespace cfsnav::testing
