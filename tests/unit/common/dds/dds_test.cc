#include "common/dds/dds.h"

#include <unistd.h>

#include <thread>

#include <gtest/gtest.h>

#include "common/dds/topics.h"
#include "policy_broadcast.h"

namespace cfsnav::dds {
namespace {

using namespace std::chrono_literals;

int TestDomain(int offset) { return 1 + (static_cast<int>(::getpid()) * 7 + offset) % 200; }

TEST(DdsTest, TheDefaultTransportIsPinnedToLoopback) {
  const std::string xml = TransportXml(config::TransportConfig());
  if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
    EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  }
  config::TransportConfig file;
  file.set_cyclonedds_config("deploy/cyclonedds.xml");
  EXPECT_EQ(TransportXml(file), "file://deploy/cyclonedds.xml");
}

TEST(DdsTest, ABadConfigurationIsAClearError) {
  const auto d = Domain::Create(TestDomain(1), "<CycloneDDS><Domain><General><Bogus/></General></Domain></CycloneDDS>");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.status().message().find("dds_create_domain"), std::string::npos) << d.status().message();
}

// Transient-local keep-last 1: a reader that joins late gets the newest policy at once.
TEST(DdsTest, ALateReaderGetsTheNewestPolicyAtOnce) {
  auto domain = Domain::Create(TestDomain(2), LoopbackXml());
  ASSERT_TRUE(domain.ok()) << domain.status().message();
  auto writer = Writer<cfsnav_msg_PolicyParameters>::Create(domain->get(), &cfsnav_msg_PolicyParameters_desc,
                                                            "test/policy", Profile::kPolicy, 1, 100ms);
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  std::vector<float> data = {1, 2, 3};
  for (uint64_t v = 1; v <= 3; ++v) {
    cfsnav_msg_PolicyParameters p{};
    p.schema_version = kSchemaVersion;
    p.version = v;
    p.data._length = p.data._maximum = static_cast<uint32_t>(data.size());
    p.data._buffer = data.data();
    ASSERT_TRUE(writer->Write(p).ok());
  }
  auto reader = Reader<cfsnav_msg_PolicyParameters>::Create(domain->get(), &cfsnav_msg_PolicyParameters_desc,
                                                            "test/policy", Profile::kPolicy, 1);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  uint64_t newest = 0;
  int seen = 0;
  for (int tries = 0; tries < 50 && seen == 0; ++tries) {
    auto n = reader->Take(100ms, 10, [&](const cfsnav_msg_PolicyParameters& p, const std::string&) {
      newest = p.version;
      EXPECT_EQ(p.data._length, 3u);
    });
    if (n.ok()) seen += *n;
  }
  EXPECT_EQ(seen, 1);
  EXPECT_EQ(newest, 3u);
}

TEST(DdsTest, TakeTimesOutWhenNothingArrives) {
  auto domain = Domain::Create(TestDomain(3), LoopbackXml());
  ASSERT_TRUE(domain.ok());
  auto reader = Reader<cfsnav_msg_PolicyParameters>::Create(domain->get(), &cfsnav_msg_PolicyParameters_desc,
                                                            "test/quiet", Profile::kPolicy, 1);
  ASSERT_TRUE(reader.ok());
  EXPECT_EQ(reader->Take(20ms, 1, [](const auto&, const auto&) {}).status().code(), StatusCode::kDeadlineExceeded);
}

// A writer in an actor's partition reaches a reader of every actor's partition, which is told
// which partition it came from, and no reader of the default partition.
TEST(DdsTest, AReaderOfAPartitionPatternLearnsEachSamplesWriterPartition) {
  auto domain = Domain::Create(TestDomain(4), LoopbackXml());
  ASSERT_TRUE(domain.ok());
  const auto* desc = &cfsnav_msg_PolicyParameters_desc;
  auto any_actor = Reader<cfsnav_msg_PolicyParameters>::Create(domain->get(), desc, "test/parts", Profile::kPolicy, 1,
                                                               kAnyActorPartition);
  auto plain = Reader<cfsnav_msg_PolicyParameters>::Create(domain->get(), desc, "test/parts", Profile::kPolicy, 1);
  auto writer = Writer<cfsnav_msg_PolicyParameters>::Create(domain->get(), desc, "test/parts", Profile::kPolicy, 1,
                                                            std::chrono::milliseconds(100), ActorPartition(3));
  ASSERT_TRUE(any_actor.ok() && plain.ok() && writer.ok());
  cfsnav_msg_PolicyParameters p{};
  p.version = 9;
  ASSERT_TRUE(writer->Write(p).ok());
  std::string partition;
  uint64_t version = 0;
  for (int tries = 0; tries < 50 && version == 0; ++tries) {
    (void)any_actor->Take(100ms, 1, [&](const cfsnav_msg_PolicyParameters& s, const std::string& from) {
      version = s.version;
      partition = from;
    });
  }
  EXPECT_EQ(version, 9u);
  EXPECT_EQ(partition, "actor-3");
  EXPECT_EQ(plain->Take(200ms, 1, [](const auto&, const auto&) {}).status().code(), StatusCode::kDeadlineExceeded);
}

// A writer that leaves (an actor stopped with its batches still in the learner's queue) leaves
// its samples' partition known: it was read when the writer matched, not when the samples are
// taken, by which time Cyclone no longer knows the writer.
TEST(DdsTest, SamplesOfAWriterThatLeftKeepTheirWritersPartition) {
  auto domain = Domain::Create(TestDomain(5), LoopbackXml());
  ASSERT_TRUE(domain.ok());
  const auto* desc = &cfsnav_msg_PolicyParameters_desc;
  auto reader = Reader<cfsnav_msg_PolicyParameters>::Create(domain->get(), desc, "test/left", Profile::kTransitions, 16,
                                                            kAnyActorPartition);
  ASSERT_TRUE(reader.ok());
  {
    auto writer = Writer<cfsnav_msg_PolicyParameters>::Create(domain->get(), desc, "test/left", Profile::kTransitions,
                                                              16, std::chrono::milliseconds(100), ActorPartition(5));
    ASSERT_TRUE(writer.ok());
    for (int tries = 0; tries < 100 && !(writer->Matched().ok() && *writer->Matched() > 0); ++tries)
      std::this_thread::sleep_for(10ms);
    for (uint64_t v = 1; v <= 5; ++v) {
      cfsnav_msg_PolicyParameters p{};
      p.version = v;
      ASSERT_TRUE(writer->Write(p).ok());
    }
  }  // the writer is deleted with its 5 samples untaken
  std::this_thread::sleep_for(100ms);
  std::vector<std::string> partitions;
  for (int tries = 0; tries < 50 && partitions.size() < 5; ++tries) {
    (void)reader->Take(
        100ms, 16, [&](const cfsnav_msg_PolicyParameters&, const std::string& from) { partitions.push_back(from); });
  }
  EXPECT_EQ(partitions, std::vector<std::string>(5, "actor-5"));
}

}  // namespace
}  // namespace cfsnav::dds
