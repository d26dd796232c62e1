// The cfsnav topics over DDS (docs/architecture.md, Topics): typed endpoints that take and give the plain
// messages of messages.h, so that nothing outside common/dds sees Cyclone's types. Names are
// <prefix>/transitions, <prefix>/policy, <prefix>/actor_status; QoS from the profiles of dds.h.
// Transitions travel in a partition per actor, ActorPartition(actor_id); the learner reads all
// of kAnyActorPartition and each batch says which partition its writer is in
// (TransitionBatchMsg::writer_partition), so that ingest can refuse a batch whose actor_id is
// not its writer's. Under DDS Security each actor's permissions grant only its own partition
// (deploy/make-certs.sh), so an identity cannot write as another actor.
// A Write() may block up to the configured max_blocking_time (transitions: backpressure) and
// then fails with kDeadlineExceeded; Take() waits up to its timeout (kDeadlineExceeded when
// nothing came). One thread per endpoint.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "common/dds/messages.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::dds {

class Domain;

// The partition an actor's transitions travel in, and the pattern the learner reads. The same
// name is the actor's identity (its role in Connection::Open, its certificate's directory in
// deploy/make-certs.sh's layout): its permissions grant it this partition.
std::string ActorPartition(uint32_t actor_id);
inline constexpr const char* kAnyActorPartition = "actor-*";

// The XML a process configures Cyclone with: transport.cyclonedds_config (a file, or inline
// XML starting with '<'), else CYCLONEDDS_URI's, else the built-in loopback profile,
// deploy/cyclonedds.xml compiled in (tuned for large samples, peers on localhost, no multicast).
std::string TransportXml(const config::TransportConfig& transport);

// A domain from a process's transport config (transport.domain_id, TransportXml()), with DDS
// Security when transport.security is on (security.h): `role_identity` ("learner",
// "actor-<id>") picks this process's certificate, key and permissions unless
// security.identity names one. A participant whose permissions do not allow a topic's
// endpoint (or its partition) gets an error from Publisher/Subscriber::Create naming the topic
// (and the partition).
class Connection {
 public:
  static Expected<std::unique_ptr<Connection>> Open(const config::TransportConfig& transport,
                                                    const std::string& role_identity);
  ~Connection();
  Domain* domain() { return domain_.get(); }
  const std::string& prefix() const { return prefix_; }
  int queue_depth() const { return queue_depth_; }
  std::chrono::milliseconds max_blocking() const { return max_blocking_; }

 private:
  Connection() = default;
  std::unique_ptr<Domain> domain_;
  std::string prefix_;
  int queue_depth_ = 16;
  std::chrono::milliseconds max_blocking_{1000};
};

template <typename Msg>
class Publisher {
 public:
  // The policy's and the statuses' publishers.
  static Expected<std::unique_ptr<Publisher>> Create(Connection* connection);
  // The transitions' publisher of actor `actor_id`: in ActorPartition(actor_id), which its
  // batches' actor_id must match.
  static Expected<std::unique_ptr<Publisher>> Create(Connection* connection, uint32_t actor_id);
  virtual ~Publisher() = default;
  virtual Status Write(const Msg& msg) = 0;
  virtual Expected<int> Matched() const = 0;
};

template <typename Msg>
class Subscriber {
 public:
  static Expected<std::unique_ptr<Subscriber>> Create(Connection* connection);
  virtual ~Subscriber() = default;
  // Visits every valid sample taken (up to max); returns how many.
  virtual Expected<int> Take(std::chrono::milliseconds timeout, int max,
                             const std::function<void(const Msg&)>& visit) = 0;
};

// The topics there are (defined in topics.cc).
template <>
Expected<std::unique_ptr<Publisher<TransitionBatchMsg>>> Publisher<TransitionBatchMsg>::Create(Connection* c,
                                                                                               uint32_t actor_id);
template <>
Expected<std::unique_ptr<Subscriber<TransitionBatchMsg>>> Subscriber<TransitionBatchMsg>::Create(Connection* c);
template <>
Expected<std::unique_ptr<Publisher<PolicyMsg>>> Publisher<PolicyMsg>::Create(Connection* c);
template <>
Expected<std::unique_ptr<Subscriber<PolicyMsg>>> Subscriber<PolicyMsg>::Create(Connection* c);
template <>
Expected<std::unique_ptr<Publisher<ActorStatusMsg>>> Publisher<ActorStatusMsg>::Create(Connection* c);
template <>
Expected<std::unique_ptr<Subscriber<ActorStatusMsg>>> Subscriber<ActorStatusMsg>::Create(Connection* c);

}  // namespace cfsnav::dds
