#include "common/dds/topics.h"

#include <algorithm>
#include <vector>

#include "actor_status.h"
#include "common/dds/dds.h"
#include "policy.h"
#include "transitions.h"

namespace cfsnav::dds {
namespace {

template <typename T>
std::span<const T> View(const T* buffer, uint32_t length) {
  return buffer == nullptr ? std::span<const T>() : std::span<const T>(buffer, length);
}

template <typename Seq, typename T>
void Borrow(std::span<const T> from, Seq* seq) {
  seq->_length = seq->_maximum = static_cast<uint32_t>(from.size());
  seq->_buffer = const_cast<T*>(from.data());  // Cyclone only reads it during the write
  seq->_release = false;
}

// One implementation per topic: the wire type, its descriptor, its name, its profile, and the
// two conversions.
struct TransitionsTopic {
  using Wire = cfsnav_msg_TransitionBatch;
  using Msg = TransitionBatchMsg;
  static constexpr const char* kName = "/transitions";
  static constexpr Profile kProfile = Profile::kTransitions;
  static const dds_topic_descriptor_t* Desc() { return &cfsnav_msg_TransitionBatch_desc; }
  std::vector<cfsnav_msg_UavStep> wire_steps;
  std::vector<uint8_t> frames;
  std::vector<UavStepMsg> steps;

  void ToWire(const Msg& m, Wire* w) {
    wire_steps.resize(m.steps.size());
    frames.clear();
    for (std::size_t i = 0; i < m.steps.size(); ++i) {
      const UavStepMsg& s = m.steps[i];
      cfsnav_msg_UavStep& o = wire_steps[i];
      o = cfsnav_msg_UavStep{};
      o.uav = s.uav;
      o.episode_start = s.episode_start;
      if (s.episode_start) frames.insert(frames.end(), s.first_frame.begin(), s.first_frame.end());
      frames.insert(frames.end(), s.next_frame.begin(), s.next_frame.end());
      std::copy(s.first_vec.begin(), s.first_vec.end(), o.first_vec);
      std::copy(s.action.begin(), s.action.end(), o.action);
      o.reward = s.reward;
      o.terminal = s.terminal;
      o.truncated = s.truncated;
      std::copy(s.next_vec.begin(), s.next_vec.end(), o.next_vec);
    }
    *w = Wire{};
    w->schema_version = m.schema_version;
    w->actor_id = m.actor_id;
    w->seq = m.seq;
    w->policy_version = m.policy_version;
    w->height = m.height;
    w->width = m.width;
    w->depth_bits = m.depth_bits;
    Borrow(std::span<const cfsnav_msg_UavStep>(wire_steps), &w->steps);
    Borrow(std::span<const uint8_t>(frames), &w->frames);
  }
  // Frames are cut from `frames` by the declared shape. When their total is not what the steps
  // declare, every frame is left empty, so that CheckTransitions refuses the batch (kShape).
  Msg FromWire(const Wire& w) {
    const auto wire = View(w.steps._buffer, w.steps._length);
    const auto all_frames = View(w.frames._buffer, w.frames._length);
    const std::size_t frame_bytes = std::size_t{w.height} * w.width * (w.depth_bits == 16 ? 2 : 1);
    std::size_t expected = 0;
    for (const cfsnav_msg_UavStep& s : wire) expected += (s.episode_start ? 2 : 1) * frame_bytes;
    const bool framed = expected == all_frames.size();
    std::size_t at = 0;
    const auto next = [&] {
      if (!framed) return std::span<const uint8_t>();
      at += frame_bytes;
      return all_frames.subspan(at - frame_bytes, frame_bytes);
    };
    steps.resize(wire.size());
    for (std::size_t i = 0; i < wire.size(); ++i) {
      const cfsnav_msg_UavStep& s = wire[i];
      UavStepMsg& o = steps[i];
      o.uav = s.uav;
      o.episode_start = s.episode_start;
      o.first_frame = s.episode_start ? next() : std::span<const uint8_t>();
      std::copy(s.first_vec, s.first_vec + 6, o.first_vec.begin());
      std::copy(s.action, s.action + 3, o.action.begin());
      o.reward = s.reward;
      o.terminal = s.terminal;
      o.truncated = s.truncated;
      std::copy(s.next_vec, s.next_vec + 6, o.next_vec.begin());
      o.next_frame = next();
    }
    return {w.schema_version, w.actor_id, w.seq, w.policy_version, w.height, w.width, w.depth_bits, steps};
  }
};

struct PolicyTopic {
  using Wire = cfsnav_msg_PolicyParameters;
  using Msg = PolicyMsg;
  static constexpr const char* kName = "/policy";
  static constexpr Profile kProfile = Profile::kPolicy;
  static const dds_topic_descriptor_t* Desc() { return &cfsnav_msg_PolicyParameters_desc; }
  void ToWire(const Msg& m, Wire* w) {
    *w = Wire{};
    w->schema_version = m.schema_version;
    w->version = m.version;
    w->learner_step = m.learner_step;
    w->fingerprint = m.fingerprint;
    w->crc32 = m.crc32;
    Borrow(m.data, &w->data);
    w->published_unix_ns = m.published_unix_ns;
  }
  Msg FromWire(const Wire& w) {
    return {w.schema_version, w.version, w.learner_step, w.fingerprint, w.crc32, View(w.data._buffer, w.data._length),
            w.published_unix_ns};
  }
};

struct StatusTopic {
  using Wire = cfsnav_msg_ActorStatus;
  using Msg = ActorStatusMsg;
  static constexpr const char* kName = "/actor_status";
  static constexpr Profile kProfile = Profile::kStatus;
  static const dds_topic_descriptor_t* Desc() { return &cfsnav_msg_ActorStatus_desc; }
  void ToWire(const Msg& m, Wire* w) {
    *w = Wire{};
    w->schema_version = m.schema_version;
    w->actor_id = m.actor_id;
    w->host = const_cast<char*>(m.host.c_str());
    w->env_steps = m.env_steps;
    w->episodes = m.episodes;
    w->steps_per_second = m.steps_per_second;
    w->policy_version = m.policy_version;
    w->success_rate = m.success_rate;
    w->spl = m.spl;
    w->extra_distance = m.extra_distance;
    w->average_speed = m.average_speed;
    w->episode_return = m.episode_return;
    w->policy_latency_ms = m.policy_latency_ms;
  }
  Msg FromWire(const Wire& w) {
    return {w.schema_version, w.actor_id, w.host == nullptr ? std::string() : std::string(w.host), w.env_steps, w.episodes,
            w.policy_version, w.steps_per_second, w.success_rate, w.spl, w.extra_distance, w.average_speed,
            w.episode_return, w.policy_latency_ms};
  }
};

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
    return reader_.Take(timeout, max, [&](const typename Topic::Wire& w) { visit(topic_.FromWire(w)); });
  }

 private:
  Reader<typename Topic::Wire> reader_;
  Topic topic_;
};

template <typename Topic>
Expected<std::unique_ptr<Publisher<typename Topic::Msg>>> MakePublisher(Connection* c) {
  CFSNAV_ASSIGN_OR_RETURN(auto w, Writer<typename Topic::Wire>::Create(c->domain(), Topic::Desc(), c->prefix() + Topic::kName,
                                                                        Topic::kProfile, c->queue_depth(), c->max_blocking()));
  return std::unique_ptr<Publisher<typename Topic::Msg>>(new TopicPublisher<Topic>(std::move(w)));
}

template <typename Topic>
Expected<std::unique_ptr<Subscriber<typename Topic::Msg>>> MakeSubscriber(Connection* c) {
  CFSNAV_ASSIGN_OR_RETURN(auto r, Reader<typename Topic::Wire>::Create(c->domain(), Topic::Desc(), c->prefix() + Topic::kName,
                                                                        Topic::kProfile, c->queue_depth()));
  return std::unique_ptr<Subscriber<typename Topic::Msg>>(new TopicSubscriber<Topic>(std::move(r)));
}

}  // namespace

Expected<std::unique_ptr<Connection>> Connection::Open(int domain_id, const std::string& xml, const std::string& prefix,
                                                       int queue_depth, std::chrono::milliseconds max_blocking) {
  std::unique_ptr<Connection> c(new Connection());
  CFSNAV_ASSIGN_OR_RETURN(c->domain_, Domain::Create(domain_id, xml));
  c->prefix_ = prefix;
  c->queue_depth_ = queue_depth;
  c->max_blocking_ = max_blocking;
  return c;
}

Expected<std::unique_ptr<Connection>> Connection::Open(const config::TransportConfig& t) {
  return Open(t.domain_id(), TransportXml(t), t.topic_prefix(), t.transitions_queue_depth(),
              std::chrono::milliseconds(t.max_blocking_time_ms()));
}

Connection::~Connection() = default;

template <>
Expected<std::unique_ptr<Publisher<TransitionBatchMsg>>> Publisher<TransitionBatchMsg>::Create(Connection* c) {
  return MakePublisher<TransitionsTopic>(c);
}
template <>
Expected<std::unique_ptr<Subscriber<TransitionBatchMsg>>> Subscriber<TransitionBatchMsg>::Create(Connection* c) {
  return MakeSubscriber<TransitionsTopic>(c);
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
