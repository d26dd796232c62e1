// RAII over Cyclone DDS's C API: internal to common/dds (and its own tests); everything else
// uses topics.h and messages.h, which carry no Cyclone types. A Domain owns the domain
// (created from the transport XML, so every process picks its network explicitly) and its
// participant; Writer<T> and Reader<T> own typed endpoints whose QoS comes from one of the
// profiles below, defined in one place (dds.cc). Every return code is checked and turned into
// a Status with dds_strretcode's text.
// Entities are thread-safe per Cyclone; a Reader's Take() is called by one thread, while
// Cyclone's listener thread records the partitions of the writers it matches (WriterPartitions:
// thread-safe).
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "common/util/mutex.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::dds {

// The QoS of each topic family (docs/architecture.md, Topics).
enum class Profile {
  kTransitions,  // reliable, keep-all within a bounded cache; writes block up to max_blocking_time
  kPolicy,       // reliable, transient-local, keep-last 1
  kStatus,       // reliable, keep-last 1 per key, liveliness
};

// "what: DDS_RETCODE_... (text)" for a negative return code.
Status FromRetcode(dds_return_t rc, const std::string& what);

// deploy/cyclonedds.xml, compiled in (TransportXml, topics.h, falls back to it).
const char* LoopbackXml();

// An owned entity handle.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept;
  ~Entity();
  dds_entity_t get() const { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

// Name-value pairs of a participant's QoS property list.
using Properties = std::vector<std::pair<std::string, std::string>>;

class Domain {
 public:
  // `participant_properties` go into the participant's QoS (DDS Security's dds.sec.*).
  static Expected<std::unique_ptr<Domain>> Create(int domain_id, const std::string& xml,
                                                  const Properties& participant_properties = {});
  dds_entity_t participant() const { return participant_.get(); }
  // A topic of type `desc` named name (created once per name and domain).
  Expected<dds_entity_t> Topic(const dds_topic_descriptor_t* desc, const std::string& name);

 private:
  Domain() = default;
  Entity domain_;  // deleting it deletes everything created in it (declared first, deleted last)
  Entity participant_;
};

// The QoS of a profile; max_blocking_time applies to kTransitions writers. A non-empty
// `partition` puts the endpoint in that partition (a reader's may hold '*' wildcards), else in
// the default one.
Expected<dds_qos_t*> MakeQos(Profile profile, int queue_depth, std::chrono::milliseconds max_blocking_time,
                             const std::string& partition = "");

// The first partition of each writer a reader matched ("" for the default one), recorded when
// the writer matches, from Cyclone's listener thread: a writer that leaves (an actor stopped,
// its last batches still queued at the reader) is no longer known to Cyclone when its samples
// are taken, and its partition would read as "". Bounded: past kMaxWriters it starts again
// (each writer is then read again at its next sample, while it is still matched).
// Thread-safe; its address is given to Cyclone, so it lives on the heap and outlives the reader.
class WriterPartitions {
 public:
  static constexpr std::size_t kMaxWriters = 4096;
  WriterPartitions() = default;
  ~WriterPartitions();
  // The partition of `publication`, a writer matched by `reader` now or before.
  std::string Of(dds_entity_t reader, dds_instance_handle_t publication) CFSNAV_EXCLUDES(mu_);
  // A listener that records every matched writer of the reader it is given to.
  dds_listener_t* NewListener();

 private:
  static void OnSubscriptionMatched(dds_entity_t reader, dds_subscription_matched_status_t status, void* self);
  void Record(dds_entity_t reader, dds_instance_handle_t publication) CFSNAV_EXCLUDES(mu_);
  Mutex mu_;
  std::unordered_map<dds_instance_handle_t, std::string> partitions_ CFSNAV_GUARDED_BY(mu_);
};

class EndpointBase {
 protected:
  static Expected<Entity> MakeWriter(Domain* domain, const dds_topic_descriptor_t* desc, const std::string& topic,
                                     Profile profile, int queue_depth, std::chrono::milliseconds max_blocking,
                                     const std::string& partition);
  // `partitions` (kept alive by the caller until the reader is deleted) records the partition
  // of each writer it matches.
  static Expected<Entity> MakeReader(Domain* domain, const dds_topic_descriptor_t* desc, const std::string& topic,
                                     Profile profile, int queue_depth, const std::string& partition,
                                     WriterPartitions* partitions);
  // Blocks until `reader` has data or timeout passes (kDeadlineExceeded); *waitset is created on
  // first use.
  static Status WaitForData(dds_entity_t reader, Entity* waitset, std::chrono::milliseconds timeout);
};

template <typename T>
class Writer : EndpointBase {
 public:
  static Expected<Writer> Create(Domain* domain, const dds_topic_descriptor_t* desc, const std::string& topic,
                                 Profile profile, int queue_depth, std::chrono::milliseconds max_blocking,
                                 const std::string& partition = "") {
    CFSNAV_ASSIGN_OR_RETURN(Entity w, MakeWriter(domain, desc, topic, profile, queue_depth, max_blocking, partition));
    return Writer(std::move(w));
  }
  // kDeadlineExceeded when the reader's resource limits stayed full for max_blocking_time.
  Status Write(const T& sample) {
    const dds_return_t rc = dds_write(writer_.get(), &sample);
    if (rc == DDS_RETCODE_TIMEOUT) return DeadlineExceeded("dds_write: the reader is full (timed out)");
    return rc < 0 ? FromRetcode(rc, "dds_write") : Status::Ok();
  }
  // Number of matched readers.
  Expected<int> Matched() const {
    dds_publication_matched_status_t s;
    const dds_return_t rc = dds_get_publication_matched_status(writer_.get(), &s);
    if (rc < 0) return FromRetcode(rc, "dds_get_publication_matched_status");
    return static_cast<int>(s.current_count);
  }

 private:
  explicit Writer(Entity w) : writer_(std::move(w)) {}
  Entity writer_;
};

template <typename T>
class Reader : EndpointBase {
 public:
  static Expected<Reader> Create(Domain* domain, const dds_topic_descriptor_t* desc, const std::string& topic,
                                 Profile profile, int queue_depth, const std::string& partition = "") {
    auto partitions = std::make_unique<WriterPartitions>();
    CFSNAV_ASSIGN_OR_RETURN(Entity r,
                            MakeReader(domain, desc, topic, profile, queue_depth, partition, partitions.get()));
    return Reader(std::move(partitions), std::move(r));
  }
  Reader(Reader&&) noexcept = default;
  // None: it would free the old reader's partitions before deleting the old reader.
  Reader& operator=(Reader&&) = delete;
  // Waits up to `timeout` for data, then hands every valid sample taken (up to max) to
  // `visit` with the partition of the writer that sent it (borrowed memory: copy what you
  // keep). Returns how many were visited.
  Expected<int> Take(std::chrono::milliseconds timeout, int max,
                     const std::function<void(const T&, const std::string& writer_partition)>& visit) {
    CFSNAV_RETURN_IF_ERROR(Wait(timeout));
    constexpr int kBatch = 16;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    int visited = 0;
    while (visited < max) {
      const dds_return_t n = dds_take(reader_.get(), samples, infos, kBatch, std::min(kBatch, max - visited));
      if (n < 0) return FromRetcode(n, "dds_take");
      if (n == 0) break;
      for (int i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          visit(*static_cast<const T*>(samples[i]), partitions_->Of(reader_.get(), infos[i].publication_handle));
          ++visited;
        }
      }
      const dds_return_t rc = dds_return_loan(reader_.get(), samples, n);
      if (rc < 0) return FromRetcode(rc, "dds_return_loan");
    }
    return visited;
  }

 private:
  Reader(std::unique_ptr<WriterPartitions> partitions, Entity r)
      : partitions_(std::move(partitions)), reader_(std::move(r)) {}
  Status Wait(std::chrono::milliseconds timeout) { return WaitForData(reader_.get(), &waitset_, timeout); }
  // Declared before reader_: deleted after it, so no listener call outlives it.
  std::unique_ptr<WriterPartitions> partitions_;
  Entity reader_;
  Entity waitset_;
};

}  // namespace cfsnav::dds
