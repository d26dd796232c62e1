#include "common/dds/dds.h"

#include "common/dds/loopback_xml.h"
#include "common/dds/topics.h"

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cfsnav::dds {

Status FromRetcode(dds_return_t rc, const std::string& what) {
  return Internal(what + ": " + dds_strretcode(rc < 0 ? -rc : rc) + " (" + std::to_string(rc) + ")");
}

const char* LoopbackXml() { return generated::kLoopbackXml; }

std::string TransportXml(const config::TransportConfig& t) {
  const std::string& given = t.cyclonedds_config();
  if (!given.empty()) {
    if (given.front() == '<') return given;
    return "file://" + given;
  }
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') return uri;
  return LoopbackXml();
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);
}

Expected<std::unique_ptr<Domain>> Domain::Create(int domain_id, const std::string& xml,
                                                 const Properties& participant_properties) {
  std::unique_ptr<Domain> d(new Domain());
  const dds_entity_t domain = dds_create_domain(static_cast<dds_domainid_t>(domain_id), xml.c_str());
  if (domain < 0) {
    return FromRetcode(domain, "dds_create_domain(" + std::to_string(domain_id) +
                                   ") (check the Cyclone DDS XML: transport.cyclonedds_config or CYCLONEDDS_URI)");
  }
  d->domain_ = Entity(domain);
  dds_qos_t* qos = dds_create_qos();
  if (qos == nullptr) return ResourceExhausted("dds_create_qos");
  for (const auto& [name, value] : participant_properties) dds_qset_prop(qos, name.c_str(), value.c_str());
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain_id), qos, nullptr);
  dds_delete_qos(qos);
  if (participant < 0) {
    return FromRetcode(participant, participant_properties.empty()
                                        ? "dds_create_participant"
                                        : "dds_create_participant with DDS Security (check the certificates, the "
                                          "signatures of governance and permissions, and their validity dates)");
  }
  d->participant_ = Entity(participant);
  return d;
}

Expected<dds_entity_t> Domain::Topic(const dds_topic_descriptor_t* desc, const std::string& name) {
  const dds_entity_t topic = dds_create_topic(participant(), desc, name.c_str(), nullptr, nullptr);
  if (topic < 0) return FromRetcode(topic, "dds_create_topic(" + name + ")");
  return topic;  // owned by the participant
}

Expected<dds_qos_t*> MakeQos(Profile profile, int queue_depth, std::chrono::milliseconds max_blocking_time,
                             const std::string& partition) {
  dds_qos_t* q = dds_create_qos();
  if (q == nullptr) return ResourceExhausted("dds_create_qos");
  // On an endpoint's QoS, Cyclone gives it to the implicit publisher or subscriber it creates.
  if (!partition.empty()) dds_qset_partition1(q, partition.c_str());
  switch (profile) {
    case Profile::kTransitions:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(max_blocking_time.count()));
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      // Bounded: a full reader makes writers block (backpressure), not drop.
      dds_qset_resource_limits(q, queue_depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
      break;
    case Profile::kPolicy:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case Profile::kStatus:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(3));
      break;
  }
  return q;
}

namespace {

// The first partition of the matched writer `publication` of `reader` ("" for the default
// one, or when the writer is no longer matched).
std::string MatchedWriterPartition(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* writer = dds_get_matched_publication_data(reader, publication);
  if (writer == nullptr) return "";
  std::string first;
  uint32_t n = 0;
  char** names = nullptr;
  if (writer->qos != nullptr && dds_qget_partition(writer->qos, &n, &names)) {
    if (n > 0 && names[0] != nullptr) first = names[0];
    for (uint32_t i = 0; i < n; ++i) dds_free(names[i]);
    dds_free(names);
  }
  dds_builtintopic_free_endpoint(writer);
  return first;
}

// A writer when `partitions` is null, else a reader whose listener records into it.
Expected<Entity> MakeEndpoint(Domain* domain, const dds_topic_descriptor_t* desc, const std::string& topic_name,
                              Profile profile, int queue_depth, std::chrono::milliseconds max_blocking,
                              const std::string& partition, WriterPartitions* partitions) {
  const bool writer = partitions == nullptr;
  CFSNAV_ASSIGN_OR_RETURN(const dds_entity_t topic, domain->Topic(desc, topic_name));
  CFSNAV_ASSIGN_OR_RETURN(dds_qos_t * qos, MakeQos(profile, queue_depth, max_blocking, partition));
  // The listener is given at creation: a writer may match before any later call could set it.
  dds_listener_t* listener = writer ? nullptr : partitions->NewListener();
  const dds_entity_t e = writer ? dds_create_writer(domain->participant(), topic, qos, nullptr)
                                : dds_create_reader(domain->participant(), topic, qos, listener);
  if (listener != nullptr) dds_delete_listener(listener);
  dds_delete_qos(qos);
  if (e < 0) {
    return FromRetcode(e, std::string(writer ? "dds_create_writer(" : "dds_create_reader(") + topic_name +
                              (partition.empty() ? "" : ", partition " + partition) + ")");
  }
  return Entity(e);
}

}  // namespace

Expected<Entity> EndpointBase::MakeWriter(Domain* domain, const dds_topic_descriptor_t* desc, const std::string& topic,
                                          Profile profile, int queue_depth, std::chrono::milliseconds max_blocking,
                                          const std::string& partition) {
  return MakeEndpoint(domain, desc, topic, profile, queue_depth, max_blocking, partition, nullptr);
}

Expected<Entity> EndpointBase::MakeReader(Domain* domain, const dds_topic_descriptor_t* desc, const std::string& topic,
                                          Profile profile, int queue_depth, const std::string& partition,
                                          WriterPartitions* partitions) {
  return MakeEndpoint(domain, desc, topic, profile, queue_depth, std::chrono::milliseconds(0), partition, partitions);
}

// `this` reaches Cyclone's listener thread through libddsc, which TSan does not see (it is not
// instrumented), so it would take the listener's first touch of the object for a race with its
// construction, and the destruction for one with the last call. This counter makes the edges
// of the hand-off visible: released before a reader exists, acquired at each call's start and
// released at its end, acquired again at destruction (after dds_delete, which waits for the
// reader's listener calls). It lives outside the objects, whose memory it orders. The memory
// model gives the same order without it.
namespace {
std::atomic<uint64_t> listener_handoffs{0};
}  // namespace

WriterPartitions::~WriterPartitions() { (void)listener_handoffs.load(std::memory_order_acquire); }

dds_listener_t* WriterPartitions::NewListener() {
  listener_handoffs.fetch_add(1, std::memory_order_release);
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_subscription_matched(listener, &WriterPartitions::OnSubscriptionMatched);
  return listener;
}

void WriterPartitions::OnSubscriptionMatched(dds_entity_t reader, const dds_subscription_matched_status_t status,
                                             void* self) {
  // Every writer matched now: a status may stand for several matches since the last call.
  if (status.current_count_change <= 0 && status.total_count_change <= 0) return;
  dds_instance_handle_t handles[64];
  const dds_return_t n = dds_get_matched_publications(reader, handles, 64);
  auto* partitions = static_cast<WriterPartitions*>(self);
  (void)listener_handoffs.load(std::memory_order_acquire);
  for (dds_return_t i = 0; i < n && i < 64; ++i) partitions->Record(reader, handles[i]);
  // More than 64 matched writers: the newest, and the rest when their samples are taken.
  if (n > 64) partitions->Record(reader, status.last_publication_handle);
  listener_handoffs.fetch_add(1, std::memory_order_release);
}

void WriterPartitions::Record(dds_entity_t reader, dds_instance_handle_t publication) {
  {
    MutexLock lock(&mu_);
    if (partitions_.contains(publication)) return;
  }
  std::string partition = MatchedWriterPartition(reader, publication);
  MutexLock lock(&mu_);
  if (partitions_.size() >= kMaxWriters) partitions_.clear();
  partitions_.emplace(publication, std::move(partition));
}

std::string WriterPartitions::Of(dds_entity_t reader, dds_instance_handle_t publication) {
  {
    MutexLock lock(&mu_);
    if (const auto it = partitions_.find(publication); it != partitions_.end()) return it->second;
  }
  Record(reader, publication);
  MutexLock lock(&mu_);
  const auto it = partitions_.find(publication);
  return it == partitions_.end() ? std::string() : it->second;
}

Status EndpointBase::WaitForData(dds_entity_t reader, Entity* waitset, std::chrono::milliseconds timeout) {
  if (waitset->get() == 0) {
    const dds_entity_t ws = dds_create_waitset(dds_get_participant(reader));
    if (ws < 0) return FromRetcode(ws, "dds_create_waitset");
    *waitset = Entity(ws);
    const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
    if (cond < 0) return FromRetcode(cond, "dds_create_readcondition");
    const dds_return_t rc = dds_waitset_attach(ws, cond, 0);
    if (rc < 0) return FromRetcode(rc, "dds_waitset_attach");
  }
  const dds_return_t n = dds_waitset_wait(waitset->get(), nullptr, 0, DDS_MSECS(timeout.count()));
  if (n < 0) return FromRetcode(n, "dds_waitset_wait");
  if (n == 0) return DeadlineExceeded("no sample within " + std::to_string(timeout.count()) + " ms");
  return Status::Ok();
}

}  // namespace cfsnav::dds
