// The exported ONNX model, read by runtimes cfsnav did not write: OpenCV's DNN module computes
// the policy library's commands to 1e-4 (clipped depths included), and python3-onnx's checker
// and strict shape inference accept it, for the quick-start and paper networks, CFS and SAC+RAE,
// the masks at every position, both action modes and a bf16-trained config.
#include "flight/onnx_export.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include <onnx/onnx.pb.h>
#include "flight/policy_metadata.h"
#include "tests/support/initialised_policy.h"
#include "tests/support/onnx_runtimes.h"

namespace cfsnav::flight {
namespace {

namespace fs = std::filesystem;
using testing::InitialisedPolicy;
using testing::RepoConfig;

struct Case {
  std::string name;
  config::Config config;
};

std::vector<Case> Cases() {
  config::Config every_mask = RepoConfig("quickstart.pbtxt");
  auto* cfs = every_mask.mutable_network()->mutable_cfs();
  cfs->set_on_actor_input(true);
  cfs->set_on_hidden2(true);
  every_mask.mutable_uav()->set_action_mode(config::UavConfig::LATERAL);
  every_mask.mutable_sac()->set_precision(config::BF16);
  return {{"quickstart", RepoConfig("quickstart.pbtxt")},
          {"quickstart_sac_rae", RepoConfig("baseline/quickstart.pbtxt")},
          {"paper_cpu", RepoConfig("paper/train_cpu.pbtxt")},
          {"paper_playground_sac_rae", RepoConfig("baseline/train_playground.pbtxt")},
          {"every_mask_lateral_bf16", every_mask}};
}

class OnnxExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cfsnav_onnx_export_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Export(const Case& c, std::unique_ptr<PolicyRuntime>* runtime, int batch = 1) {
    auto created = PolicyRuntime::Create(InitialisedPolicy(c.config, 11));
    EXPECT_TRUE(created.ok()) << created.status().message();
    *runtime = *std::move(created);
    auto bytes = OnnxModelBytes(**runtime, batch);
    EXPECT_TRUE(bytes.ok()) << bytes.status().message();
    const std::string path = (dir_ / (c.name + "-batch" + std::to_string(batch) + ".onnx")).string();
    std::ofstream(path, std::ios::binary) << *bytes;
    return path;
  }

  fs::path dir_;
};

TEST_F(OnnxExportTest, OpenCvComputesTheLibrarysCommandsToOneInTenThousand) {
  for (const Case& c : Cases()) {
    for (int uavs : {1, 8}) {
      std::unique_ptr<PolicyRuntime> runtime;
      const std::string path = Export(c, &runtime, uavs);
      cv::dnn::Net net = cv::dnn::readNetFromONNX(path);
      ASSERT_FALSE(net.empty()) << c.name;
      const ObservationShape s = runtime->shape();
      const testing::Observations o = testing::RandomObservations(c.config, uavs, 100 + uavs);
      std::vector<float> ours(static_cast<std::size_t>(uavs) * 3);
      ASSERT_TRUE(runtime->Act(uavs, o.depth, o.goal, o.velocity, ours).ok()) << c.name;
      const std::vector<float> theirs =
          testing::OpenCvCommands(net, uavs, s.frames, s.height, s.width, o.depth, o.goal, o.velocity);
      for (std::size_t k = 0; k < ours.size(); ++k) {
        EXPECT_NEAR(theirs[k], ours[k], 1e-4) << c.name << ", " << uavs << " UAVs, value " << k;
      }
    }
  }
}

TEST_F(OnnxExportTest, PythonOnnxsCheckerAndShapeInferenceAcceptEveryModel) {
  std::vector<std::string> paths;
  for (const Case& c : Cases()) {
    for (int batch : {1, 14, 0}) {  // 0: the symbolic batch
      std::unique_ptr<PolicyRuntime> runtime;
      paths.push_back(Export(c, &runtime, batch));
    }
  }
  std::string output;
  EXPECT_TRUE(testing::PythonOnnxAccepts(paths, &output)) << output;
}

TEST_F(OnnxExportTest, TheModelCarriesItsMetadataAndMasksOnlyWhereCfsIs) {
  for (const Case& c : Cases()) {
    std::unique_ptr<PolicyRuntime> runtime;
    const std::string path = Export(c, &runtime);
    onnx::ModelProto model;
    std::ifstream in(path, std::ios::binary);
    ASSERT_TRUE(model.ParseFromIstream(&in)) << c.name;
    EXPECT_EQ(model.opset_import(0).version(), kOnnxOpset);
    std::map<std::string, std::string> meta;
    for (const auto& e : model.metadata_props()) meta[e.key()] = e.value();
    EXPECT_EQ(meta["cfsnav.updates"], "1234");
    EXPECT_EQ(meta["cfsnav.source_crc32"], "1234abcd");
    EXPECT_EQ(meta["cfsnav.camera.width"], std::to_string(c.config.camera().width()));
    EXPECT_EQ(meta["cfsnav.camera.frames"], std::to_string(c.config.camera().frame_stack()));
    EXPECT_EQ(meta["cfsnav.action_mode"],
              c.config.uav().action_mode() == config::UavConfig::LATERAL ? "LATERAL" : "YAW_RATE");
    EXPECT_EQ(meta["cfsnav.trained_precision"], config::Precision_Name(c.config.sac().precision()));
    EXPECT_NE(meta["cfsnav.config"].find("camera {"), std::string::npos);
    int masks = 0;
    for (const auto& node : model.graph().node()) masks += node.name().starts_with("actor.cfs_") ? 1 : 0;
    const policy::CfsMasks m = runtime->policy().DeterministicMasks();
    const int modules = !m.latent.empty() + !m.input.empty() + !m.hidden1.empty() + !m.hidden2.empty();
    EXPECT_EQ(masks, modules) << c.name;
    EXPECT_EQ(c.config.network().cfs().enabled(), modules > 0) << c.name;
    EXPECT_EQ(meta.count("cfsnav.cfs.open_fraction"), modules > 0 ? 1u : 0u) << c.name;
  }
}

}  // namespace
}  // namespace cfsnav::flight
