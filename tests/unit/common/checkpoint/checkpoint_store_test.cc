#include "common/checkpoint/checkpoint_store.h"

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "common/util/atomic_file.h"

namespace cfsnav::checkpoint {
namespace {

namespace fs = std::filesystem;

class CheckpointStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cfsnav_ckpt_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static checkpoint::Payload Payload(int64_t updates) {
    checkpoint::Payload p;
    p.set_updates(updates);
    p.set_policy_version(updates / 10);
    auto* t = p.add_parameters();
    t->set_name("w");
    t->set_rows(1);
    t->set_cols(3);
    for (float v : {1.0f, 2.0f, static_cast<float>(updates)}) t->add_values(v);
    return p;
  }

  fs::path dir_;
};

TEST_F(CheckpointStoreTest, WritesAtomicallyAndKeepsTheNewestThree) {
  CheckpointStore store(dir_.string(), 3);
  for (int u = 100; u <= 500; u += 100) ASSERT_TRUE(store.Write(Payload(u)).ok());
  const auto files = store.List();
  ASSERT_EQ(files.size(), 3u);
  EXPECT_NE(files.front().find("ckpt-000000000300.pb"), std::string::npos);
  for (const auto& e : fs::directory_iterator(store.directory())) {
    EXPECT_EQ(e.path().extension(), ".pb") << "left behind: " << e.path();
  }
  const auto newest = store.LoadNewestValid();
  ASSERT_TRUE(newest.ok());
  EXPECT_EQ(newest->updates(), 500);
  EXPECT_EQ(newest->parameters(0).values(2), 500.0f);
}

TEST_F(CheckpointStoreTest, TheBestCheckpointIsNeitherListedNorDeletedByKeepLast) {
  CheckpointStore store(dir_.string(), 2);
  ASSERT_TRUE(store.Write(Payload(100)).ok());
  const auto bytes = ReadWholeFile(store.List().front());
  ASSERT_TRUE(bytes.ok());
  ASSERT_TRUE(store.WriteBest(*bytes).ok());
  for (int u = 200; u <= 600; u += 100) ASSERT_TRUE(store.Write(Payload(u)).ok());
  EXPECT_EQ(store.List().size(), 2u);
  const auto best = ReadCheckpoint(store.BestPath());
  ASSERT_TRUE(best.ok()) << best.status().message();
  EXPECT_EQ(best->updates(), 100);
  EXPECT_EQ(store.LoadNewestValid()->updates(), 600);
}

TEST_F(CheckpointStoreTest, BytesThatAreNotACheckpointAreNotKeptAsBest) {
  CheckpointStore store(dir_.string(), 2);
  ASSERT_TRUE(store.Write(Payload(100)).ok());
  const auto bytes = ReadWholeFile(store.List().front());
  ASSERT_TRUE(store.WriteBest(*bytes).ok());
  EXPECT_EQ(store.WriteBest(bytes->substr(0, bytes->size() / 2)).code(), StatusCode::kDataLoss);
  EXPECT_EQ(ReadCheckpoint(store.BestPath())->updates(), 100);  // the earlier best stays
}

TEST_F(CheckpointStoreTest, APinnedCheckpointOutlivesKeepLastUntilUnpinned) {
  CheckpointStore store(dir_.string(), 1);
  ASSERT_TRUE(store.Write(Payload(100)).ok());
  const auto pinned = store.Pin(store.List().front());
  ASSERT_TRUE(pinned.ok()) << pinned.status().message();
  ASSERT_TRUE(store.Write(Payload(200)).ok());  // keep_last 1 deletes ckpt-...100
  EXPECT_EQ(store.List().size(), 1u);
  EXPECT_EQ(ReadCheckpoint(*pinned)->updates(), 100);
  EXPECT_EQ(store.ListPinned(), std::vector<std::string>{*pinned});
  EXPECT_EQ(store.PathOf(100), (fs::path(store.directory()) / "ckpt-000000000100.pb").string());
  EXPECT_EQ(CheckpointStore::UpdatesOfName(*pinned), 100);
  EXPECT_EQ(store.Pin(*pinned).status().code(), StatusCode::kInvalidArgument);  // a pin of a pin
  CheckpointStore::Unpin(*pinned);
  EXPECT_TRUE(store.ListPinned().empty());
  EXPECT_FALSE(fs::exists(*pinned));
  EXPECT_EQ(store.Pin((fs::path(store.directory()) / "ckpt-000000000100.pb").string()).status().code(),
            StatusCode::kNotFound);
}

TEST_F(CheckpointStoreTest, TheUpdateCountIsReadFromACheckpointsName) {
  EXPECT_EQ(CheckpointStore::UpdatesOfName("runs/x/checkpoints/ckpt-000000012500.pb"), 12500);
  EXPECT_EQ(CheckpointStore::UpdatesOfName("ckpt-000000000000.pb"), 0);
  EXPECT_EQ(CheckpointStore::UpdatesOfName("runs/x/checkpoints/best.pb"), std::nullopt);
  EXPECT_EQ(CheckpointStore::UpdatesOfName("ckpt-00000001250x.pb"), std::nullopt);
  EXPECT_EQ(CheckpointStore::UpdatesOfName("ckpt-000000012500.pb.tmp"), std::nullopt);
}

TEST_F(CheckpointStoreTest, ACorruptNewestIsSkippedForThePreviousOne) {
  CheckpointStore store(dir_.string(), 3);
  ASSERT_TRUE(store.Write(Payload(10)).ok());
  ASSERT_TRUE(store.Write(Payload(20)).ok());
  const std::string newest = store.List().back();
  {  // flip a byte in the middle: the CRC no longer matches
    std::fstream f(newest, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(0, std::ios::end);
    const auto size = f.tellg();
    f.seekp(size / 2);
    f.put('\x5a');
  }
  auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->updates(), 10);
  EXPECT_EQ(ReadCheckpoint(newest).status().code(), StatusCode::kDataLoss);
  fs::resize_file(store.List().front(), 7);  // and the other truncated
  const Status none = store.LoadNewestValid().status();
  EXPECT_EQ(none.code(), StatusCode::kDataLoss);  // not "no checkpoint": two are there
  EXPECT_NE(none.message().find("every checkpoint in " + store.directory() + " is corrupt (2)"), std::string::npos)
      << none.message();
  for (const std::string& f : store.List()) EXPECT_NE(none.message().find(f), std::string::npos) << none.message();
}

TEST_F(CheckpointStoreTest, NonFiniteValuesUnderAValidCrcAreRefused) {
  CheckpointStore store(dir_.string(), 5);
  ASSERT_TRUE(store.Write(Payload(10)).ok());
  checkpoint::Payload nan_weight = Payload(20);
  nan_weight.mutable_parameters(0)->set_values(1, std::numeric_limits<float>::quiet_NaN());
  ASSERT_TRUE(store.Write(nan_weight).ok());
  checkpoint::Payload inf_moment = Payload(30);
  auto* adam = inf_moment.add_optimizers();
  adam->set_name("critic");
  adam->add_second_moments()->add_values(std::numeric_limits<float>::infinity());
  ASSERT_TRUE(store.Write(inf_moment).ok());
  checkpoint::Payload nan_policy = Payload(40);
  nan_policy.add_policy(0.5f);
  nan_policy.add_policy(-std::numeric_limits<float>::quiet_NaN());
  ASSERT_TRUE(store.Write(nan_policy).ok());

  EXPECT_EQ(ReadCheckpoint(store.PathOf(20)).status().message(),
            store.PathOf(20) + ": parameter \"w\" value 1 is not finite");
  EXPECT_EQ(ReadCheckpoint(store.PathOf(30)).status().message(),
            store.PathOf(30) + ": critic optimiser's second moment \"\" value 0 is not finite");
  EXPECT_EQ(ReadCheckpoint(store.PathOf(40)).status().message(), store.PathOf(40) + ": policy value 1 is not finite");
  const auto loaded = store.LoadNewestValid();  // the three newer ones skipped
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->updates(), 10);
}

TEST_F(CheckpointStoreTest, CorruptCheckpointsSetAsideAreKeptAndOutOfKeepLastsReach) {
  CheckpointStore store(dir_.string(), 2);
  ASSERT_TRUE(store.Write(Payload(5000)).ok());
  ASSERT_TRUE(store.Write(Payload(5500)).ok());
  for (const std::string& f : store.List()) fs::resize_file(f, 9);
  auto moved = store.SetAsideCorrupt();
  ASSERT_TRUE(moved.ok()) << moved.status().message();
  EXPECT_EQ(*moved, (std::vector<std::string>{store.PathOf(5000) + ".corrupt", store.PathOf(5500) + ".corrupt"}));
  EXPECT_TRUE(store.List().empty());
  EXPECT_EQ(store.LoadNewestValid().status().code(), StatusCode::kNotFound);
  // A fresh start's checkpoints: named below the corrupt ones, and none of them is deleted.
  for (int u = 500; u <= 1500; u += 500) ASSERT_TRUE(store.Write(Payload(u)).ok());
  EXPECT_EQ(store.List(), (std::vector<std::string>{store.PathOf(1000), store.PathOf(1500)}));
  for (const std::string& f : *moved) EXPECT_EQ(fs::file_size(f), 9u) << f;
  ASSERT_TRUE(store.SetAsideCorrupt().ok());  // nothing corrupt now: nothing moves
  EXPECT_EQ(store.List().size(), 2u);
}

TEST_F(CheckpointStoreTest, AnEmptyRunDirectoryHasNoCheckpoint) {
  CheckpointStore store(dir_.string(), 3);
  EXPECT_EQ(store.LoadNewestValid().status().code(), StatusCode::kNotFound);
  EXPECT_TRUE(store.List().empty());
}

TEST_F(CheckpointStoreTest, AFailedWriteLeavesEarlierCheckpointsIntact) {
  CheckpointStore store(dir_.string(), 3);
  ASSERT_TRUE(store.Write(Payload(1)).ok());
  // A directory where checkpoint 2 would land: its rename fails (as root too).
  fs::create_directories(fs::path(store.directory()) / "ckpt-000000000002.pb" / "x");
  const Status s = store.Write(Payload(2));
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("ckpt-000000000002.pb"), std::string::npos) << s.message();
  EXPECT_FALSE(fs::exists(fs::path(store.directory()) / "ckpt-000000000002.pb.tmp"));
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->updates(), 1);
}

// The disk fills up while a checkpoint is written: RLIMIT_FSIZE makes write() fail part-way
// (EFBIG) as ENOSPC would. The error names the file, nothing partial is left, the earlier
// checkpoints load, and the next write, with room again, succeeds.
TEST_F(CheckpointStoreTest, ADiskFillingUpMidWriteLeavesEarlierCheckpointsIntact) {
  CheckpointStore store(dir_.string(), 3);
  ASSERT_TRUE(store.Write(Payload(1)).ok());
  checkpoint::Payload big = Payload(2);
  big.set_config_text(std::string(1 << 20, 'x'));  // 1 MB: the write outgrows the limit below
  rlimit before{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto previous_handler = ::signal(SIGXFSZ, SIG_IGN);  // the write fails instead of killing us
  rlimit limited = before;
  limited.rlim_cur = 64 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  const Status s = store.Write(big);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &before), 0);
  ::signal(SIGXFSZ, previous_handler);
  EXPECT_EQ(s.code(), StatusCode::kResourceExhausted);
  EXPECT_NE(s.message().find("cannot write " + store.directory() + "/ckpt-000000000002.pb.tmp"), std::string::npos)
      << s.message();
  EXPECT_EQ(store.List().size(), 1u);
  EXPECT_FALSE(fs::exists(fs::path(store.directory()) / "ckpt-000000000002.pb.tmp"));
  auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->updates(), 1);
  ASSERT_TRUE(store.Write(big).ok());
  loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->updates(), 2);
}

}  // namespace
}  // namespace cfsnav::checkpoint
