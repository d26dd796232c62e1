#include "common/dds/topics.h"

#include "common/dds/dds.h"
#include "common/dds/security.h"
#include "common/dds/topic_codecs.h"

namespace cfsnav::dds {
namespace {

template <typename Topic>
class TopicPublisher : public Publisher<typename Topic::Msg> {
 public:
  explicit TopicPublisher(Writer<typename Topic::Wire> writer) : writer_(std::move(writer)) {}
  Status Write(const typename Topic::Msg& msg) override {
    typename Topic::Wire wire;
    topic_.ToWire(msg, &wire);
    return writer_.Write(wire);
  }
  Expected<int> Matched() const override { return writer_.Matched(); }

 private:
  Writer<typename Topic::Wire> writer_;
  Topic topic_;
};

template <typename Topic>
class TopicSubscriber : public Subscriber<typename Topic::Msg> {
 public:
  explicit TopicSubscriber(Reader<typename Topic::Wire> reader) : reader_(std::move(reader)) {}
  Expected<int> Take(std::chrono::milliseconds timeout, int max,
                     const std::function<void(const typename Topic::Msg&)>& visit) override {
    return reader_.Take(timeout, max, [&](const typename Topic::Wire& w, const std::string& writer_partition) {
      typename Topic::Msg msg = topic_.FromWire(w);
      if constexpr (requires { msg.writer_partition; }) msg.writer_partition = writer_partition;
      visit(msg);
    });
  }

 private:
  Reader<typename Topic::Wire> reader_;
  Topic topic_;
};

template <typename Topic>
Expected<std::unique_ptr<Publisher<typename Topic::Msg>>> MakePublisher(Connection* c,
                                                                        const std::string& partition = "") {
  CFSNAV_ASSIGN_OR_RETURN(
      auto w, Writer<typename Topic::Wire>::Create(c->domain(), Topic::Desc(), c->prefix() + Topic::kName,
                                                   Topic::kProfile, c->queue_depth(), c->max_blocking(), partition));
  return std::unique_ptr<Publisher<typename Topic::Msg>>(new TopicPublisher<Topic>(std::move(w)));
}

template <typename Topic>
Expected<std::unique_ptr<Subscriber<typename Topic::Msg>>> MakeSubscriber(Connection* c,
                                                                          const std::string& partition = "") {
  CFSNAV_ASSIGN_OR_RETURN(auto r,
                          Reader<typename Topic::Wire>::Create(c->domain(), Topic::Desc(), c->prefix() + Topic::kName,
                                                               Topic::kProfile, c->queue_depth(), partition));
  return std::unique_ptr<Subscriber<typename Topic::Msg>>(new TopicSubscriber<Topic>(std::move(r)));
}

}  // namespace

std::string ActorPartition(uint32_t actor_id) { return "actor-" + std::to_string(actor_id); }

Expected<std::unique_ptr<Connection>> Connection::Open(const config::TransportConfig& t,
                                                       const std::string& role_identity) {
  CFSNAV_ASSIGN_OR_RETURN(const Properties security, SecurityProperties(t.security(), role_identity));
  std::unique_ptr<Connection> c(new Connection());
  CFSNAV_ASSIGN_OR_RETURN(c->domain_, Domain::Create(t.domain_id(), TransportXml(t), security));
  c->prefix_ = t.topic_prefix();
  c->queue_depth_ = t.transitions_queue_depth();
  c->max_blocking_ = std::chrono::milliseconds(t.max_blocking_time_ms());
  return c;
}

Connection::~Connection() = default;

template <>
Expected<std::unique_ptr<Publisher<TransitionBatchMsg>>> Publisher<TransitionBatchMsg>::Create(Connection* c,
                                                                                               uint32_t actor_id) {
  return MakePublisher<TransitionsTopic>(c, ActorPartition(actor_id));
}
template <>
Expected<std::unique_ptr<Subscriber<TransitionBatchMsg>>> Subscriber<TransitionBatchMsg>::Create(Connection* c) {
  return MakeSubscriber<TransitionsTopic>(c, kAnyActorPartition);
}
template <>
Expected<std::unique_ptr<Publisher<PolicyMsg>>> Publisher<PolicyMsg>::Create(Connection* c) {
  return MakePublisher<PolicyTopic>(c);
}
template <>
Expected<std::unique_ptr<Subscriber<PolicyMsg>>> Subscriber<PolicyMsg>::Create(Connection* c) {
  return MakeSubscriber<PolicyTopic>(c);
}
template <>
Expected<std::unique_ptr<Publisher<ActorStatusMsg>>> Publisher<ActorStatusMsg>::Create(Connection* c) {
  return MakePublisher<StatusTopic>(c);
}
template <>
Expected<std::unique_ptr<Subscriber<ActorStatusMsg>>> Subscriber<ActorStatusMsg>::Create(Connection* c) {
  return MakeSubscriber<StatusTopic>(c);
}

}  // namespace cfsnav::dds
