// Real DDS between two processes on loopback: a child publishes TransitionBatch samples of the
// paper's size (8 UAVs x 10 steps of 84x84 depth), the parent receives every one intact.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/dds/dds.h"
#include "common/dds/messages.h"
#include "tests/support/processes.h"
#include "transitions.h"

namespace cfsnav::dds {
namespace {

using namespace std::chrono_literals;

constexpr int kBatches = 40, kSteps = 80, kPixels = 84 * 84;

int Publish(int domain_id) {
  auto domain = Domain::Create(domain_id, LoopbackXml());
  if (!domain.ok()) return 10;
  auto writer = Writer<cfsnav_msg_TransitionBatch>::Create(domain->get(), &cfsnav_msg_TransitionBatch_desc,
                                                           "test/transitions", Profile::kTransitions, 8, 2000ms);
  if (!writer.ok()) return 11;
  for (int i = 0; i < 200; ++i) {  // wait for the reader to match
    auto m = writer->Matched();
    if (m.ok() && *m > 0) break;
    ::usleep(20000);
  }
  std::vector<uint8_t> frames(kSteps * kPixels);  // one next frame per step
  std::vector<cfsnav_msg_UavStep> steps(kSteps);
  for (int b = 0; b < kBatches; ++b) {
    for (int s = 0; s < kSteps; ++s) {
      cfsnav_msg_UavStep& st = steps[s];
      st = cfsnav_msg_UavStep{};
      st.uav = static_cast<uint16_t>(s % 8);
      st.reward = static_cast<float>(b * 1000 + s);
      std::fill_n(frames.begin() + s * kPixels, kPixels, static_cast<uint8_t>(b + s));
    }
    cfsnav_msg_TransitionBatch batch{};
    batch.schema_version = kSchemaVersion;
    batch.actor_id = 3;
    batch.seq = static_cast<uint64_t>(b);
    batch.height = batch.width = 84;
    batch.depth_bits = 8;
    batch.steps._length = batch.steps._maximum = kSteps;
    batch.steps._buffer = steps.data();
    batch.frames._length = batch.frames._maximum = static_cast<uint32_t>(frames.size());
    batch.frames._buffer = frames.data();
    for (int attempt = 0; attempt < 10; ++attempt) {  // blocked by a full reader: retry
      const Status s = writer->Write(batch);
      if (s.ok()) break;
      if (s.code() != StatusCode::kDeadlineExceeded) return 12;
    }
  }
  ::sleep(1);  // let reliable retransmissions finish before the writer goes
  return 0;
}

TEST(TransitionsBetweenProcessesTest, EveryBatchArrivesIntactAndInOrder) {
  const int domain_id = cfsnav::testing::TestDomainId(1);
  // Fork before either side touches Cyclone: a forked copy of an initialised DDS has no threads.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(Publish(domain_id));
  auto domain = Domain::Create(domain_id, LoopbackXml());
  ASSERT_TRUE(domain.ok()) << domain.status().message();
  auto reader = Reader<cfsnav_msg_TransitionBatch>::Create(domain->get(), &cfsnav_msg_TransitionBatch_desc,
                                                           "test/transitions", Profile::kTransitions, 8);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  int received = 0;
  uint64_t expected_seq = 0;
  bool intact = true;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (received < kBatches && std::chrono::steady_clock::now() < deadline) {
    auto n = reader->Take(500ms, 16, [&](const cfsnav_msg_TransitionBatch& b, const std::string&) {
      intact = intact && b.seq == expected_seq && b.steps._length == kSteps && b.frames._length == kSteps * kPixels &&
               b.frames._buffer[(kSteps - 1) * kPixels + kPixels / 2] == static_cast<uint8_t>(b.seq + kSteps - 1) &&
               b.steps._buffer[5].reward == static_cast<float>(b.seq * 1000 + 5);
      ++expected_seq;
      ++received;
    });
    ASSERT_TRUE(n.ok() || n.status().code() == StatusCode::kDeadlineExceeded) << n.status().message();
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "publisher exit " << WEXITSTATUS(status);
  EXPECT_EQ(received, kBatches);
  EXPECT_TRUE(intact);
}

}  // namespace
}  // namespace cfsnav::dds
