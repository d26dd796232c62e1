#include "common/dds/dds.h"

#include "common/dds/loopback_xml.h"
#include "common/dds/topics.h"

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

Expected<Entity> MakeEndpoint(Domain* domain, const dds_topic_descriptor_t* desc, const std::string& topic_name,
                              Profile profile, int queue_depth, std::chrono::milliseconds max_blocking,
                              const std::string& partition, bool writer) {
  CFSNAV_ASSIGN_OR_RETURN(const dds_entity_t topic, domain->Topic(desc, topic_name));
  CFSNAV_ASSIGN_OR_RETURN(dds_qos_t * qos, MakeQos(profile, queue_depth, max_blocking, partition));
  const dds_entity_t e = writer ? dds_create_writer(domain->participant(), topic, qos, nullptr)
                                : dds_create_reader(domain->participant(), topic, qos, nullptr);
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
  return MakeEndpoint(domain, desc, topic, profile, queue_depth, max_blocking, partition, true);
}

Expected<Entity> EndpointBase::MakeReader(Domain* domain, const dds_topic_descriptor_t* desc, const std::string& topic,
                                          Profile profile, int queue_depth, const std::string& partition) {
  return MakeEndpoint(domain, desc, topic, profile, queue_depth, std::chrono::milliseconds(0), partition, false);
}

std::string EndpointBase::WriterPartition(dds_entity_t reader, dds_instance_handle_t publication) {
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
