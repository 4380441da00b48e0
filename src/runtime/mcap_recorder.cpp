#include "cotrack/runtime/mcap_recorder.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <exception>
#include <optional>
#include <stdexcept>

#include "cotrack/runtime/cdr.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/ros2_mcap.hpp"
#include "type_support.hpp"

namespace cotrack::runtime {
namespace {

dds_entity_t checked(dds_entity_t e, const std::string& what) {
  if (e < 0) throw DdsError(what, e);
  return e;
}

constexpr int kDepth = 1000;

}  // namespace

/// One subscribed topic: its reader of serialized samples and, once it has had one, its channel.
struct McapRecorder::Topic {
  std::string dds_topic;
  std::string ros_type;
  QosProfile offered;
  bool is_clock = false;
  Entity topic, reader, condition;
  std::uint16_t channel = 0;
};

struct McapRecorder::State {
  State(std::filesystem::path file, bool chunked, std::string key) : mcap(std::move(file), chunked, std::move(key)) {}
  Ros2McapWriter mcap;
  std::vector<Topic> topics;  // the clock first, when there is one
  std::size_t robot_odometry_topics = 0;
  bool sim_time = false;
  std::int64_t clock_ns = 0;  // the newest rt/clock taken
  Entity waitset;
  std::exception_ptr error;
};

McapRecorder::McapRecorder(std::uint32_t domain_id, const std::vector<int>& robot_ids, std::filesystem::path file,
                           McapRecorderOptions options, std::string key)
    : participant_(domain_id, RosDistro::jazzy, options.security), state_(std::make_unique<State>(std::move(file), options.chunked, std::move(key))) {
  State& st = *state_;
  st.sim_time = options.sim_time;
  const TopicNames names = options.bindings ? options.bindings->topics() : TopicNames(options.robot_prefix);
  auto cmd_vel_type = [&](int id) {
    return options.bindings ? options.bindings->robot(id).cmd_vel_type : options.cmd_vel;
  };
  auto pose_is_stamped = [&](int id) {
    return options.bindings && options.bindings->robot(id).pose_source == PoseSource::pose;
  };
  auto add = [&]<class M>(const std::string& dds_topic, const QosProfile& offered, bool is_clock = false) {
    Topic t{dds_topic, ros_type_name<M>(), offered, is_clock, {}, {}, {}, 0};
    const dds_entity_t topic =
        dds_create_topic(participant_.handle(), detail::TypeSupport<M>::descriptor(), dds_topic.c_str(), nullptr, nullptr);
    refuse_if_not_allowed(topic, participant_, "publish or subscribe", dds_topic);
    t.topic = Entity(checked(topic, "cannot create DDS topic " + dds_topic));
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(q, offered.durability == QosProfile::Durability::transient_local
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
    // A transient-local writer hands its history only to a reliable reader.
    if (offered.durability == QosProfile::Durability::transient_local)
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, kDepth);
    const dds_entity_t r = dds_create_reader(participant_.handle(), t.topic.get(), q, nullptr);
    dds_delete_qos(q);
    refuse_if_not_allowed(r, participant_, "subscribe", dds_topic);
    t.reader = Entity(checked(r, "cannot create a DDS reader on " + dds_topic));
    t.condition = Entity(checked(dds_create_readcondition(t.reader.get(), DDS_ANY_STATE),
                                 "cannot create a read condition on " + dds_topic));
    st.topics.push_back(std::move(t));
  };
  if (options.sim_time) add.operator()<wire::Clock>(TopicNames::clock(), QosProfile::publish_default(), true);
  add.operator()<wire::Odometry>(TopicNames::leader_odom(), QosProfile::publish_default());
  for (const int id : robot_ids)
    if (pose_is_stamped(id)) add.operator()<wire::PoseStamped>(names.odom(id), QosProfile::publish_default());
    else add.operator()<wire::Odometry>(names.odom(id), QosProfile::publish_default());
  st.robot_odometry_topics = robot_ids.size();
  add.operator()<wire::Origin>(TopicNames::origin(), QosProfile::origin());
  add.operator()<wire::Broadcast>(TopicNames::leader_broadcast(), QosProfile::broadcast());
  for (const int id : robot_ids) {
    if (cmd_vel_type(id) == CmdVelType::twist)
      add.operator()<wire::Twist>(names.cmd_vel(id), QosProfile::publish_default());
    else
      add.operator()<wire::TwistStamped>(names.cmd_vel(id), QosProfile::publish_default());
    add.operator()<wire::Broadcast>(names.broadcast(id), QosProfile::broadcast());
    if (options.sim_time) add.operator()<wire::Ready>(names.ready(id), QosProfile::ready());
    add.operator()<wire::Ready>(names.started(id), QosProfile::started());
  }
  st.waitset = Entity(checked(dds_create_waitset(participant_.handle()), "cannot create a DDS waitset"));
  for (const Topic& t : st.topics)
    checked(dds_waitset_attach(st.waitset.get(), t.condition.get(), 0), "cannot attach to a DDS waitset");
  thread_ = std::thread([this] { run(); });
}

McapRecorder::~McapRecorder() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  // Not closed: the McapWriter removes its temporary.
}

std::size_t McapRecorder::robot_odometry_matched() const {
  std::size_t n = 0;
  // The robots' odometry readers follow the clock's, when there is one, and the leader's.
  const std::size_t first = (state_->sim_time ? 1 : 0) + 1;
  for (std::size_t i = first; i < first + state_->robot_odometry_topics; ++i) {
    dds_subscription_matched_status_t s{};
    if (dds_get_subscription_matched_status(state_->topics[i].reader.get(), &s) >= 0 && s.current_count > 0) ++n;
  }
  return n;
}

void McapRecorder::take_all() {
  State& st = *state_;
  constexpr std::size_t kBatch = 64;
  std::vector<std::uint8_t> bytes;
  for (Topic& t : st.topics) {
    for (;;) {
      ddsi_serdata* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_takecdr(t.reader.get(), samples, kBatch, infos, DDS_ANY_STATE);
      if (n < 0) throw DdsError("cannot take from " + t.dds_topic, n);
      const std::int64_t taken_ns = system_now_ns();
      for (dds_return_t i = 0; i < n; ++i) {
        const bool valid = infos[i].valid_data;
        if (valid) {
          bytes.resize(ddsi_serdata_size(samples[i]));
          ddsi_serdata_to_ser(samples[i], 0, bytes.size(), bytes.data());
        }
        ddsi_serdata_unref(samples[i]);
        if (!valid) continue;
        if (t.is_clock)
          if (const wire::Decoded<wire::Clock> c = wire::decode<wire::Clock>(bytes.data(), bytes.size()); c.message)
            st.clock_ns = std::max(st.clock_ns, nanoseconds_of(c.message->clock));
        if (t.channel == 0) t.channel = st.mcap.add_topic(t.dds_topic, t.ros_type, t.offered);
        st.mcap.write(t.channel, st.sim_time ? st.clock_ns : taken_ns, infos[i].source_timestamp, bytes);
        ++messages_;
      }
      if (static_cast<std::size_t>(n) < kBatch) break;
    }
  }
}

void McapRecorder::run() {
  try {
    while (!stop_) {
      const dds_return_t n = dds_waitset_wait(state_->waitset.get(), nullptr, 0, DDS_MSECS(50));
      if (n < 0) throw DdsError("cannot wait on the recorder's waitset", n);
      take_all();
    }
  } catch (...) {
    state_->error = std::current_exception();
  }
}

void McapRecorder::close() {
  if (closed_) return;
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (state_->error) std::rethrow_exception(state_->error);
  take_all();
  state_->mcap.close();
  closed_ = true;
}

}  // namespace cotrack::runtime
