#include "cotrack/runtime/fleet_topics.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>

#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/ros2_mcap.hpp"
#include "tf2_msgs/msg/TFMessage.h"
#include "type_support.hpp"

namespace cotrack::runtime {
namespace {

dds_entity_t checked(dds_entity_t e, const std::string& what) {
  if (e < 0) throw DdsError(what, e);
  return e;
}

constexpr int kDepth = 1000;

}  // namespace

FleetTopicReaders::FleetTopicReaders(const Participant& participant, const std::vector<int>& robot_ids,
                                     const FleetTopicOptions& options)
    : participant_(participant) {
  const TopicNames names = options.bindings ? options.bindings->topics() : TopicNames(options.robot_prefix);
  auto cmd_vel_type = [&](int id) { return options.bindings ? options.bindings->robot(id).cmd_vel_type : options.cmd_vel; };
  auto pose_is_stamped = [&](int id) {
    return options.bindings && options.bindings->robot(id).pose_source == PoseSource::pose;
  };
  auto add = [&](const dds_topic_descriptor_t* descriptor, const std::string& ros_type, const std::string& dds_topic,
                 const QosProfile& offered, FleetTopicKind kind, int robot) {
    FleetTopic t{dds_topic, ros_type, offered, kind, robot, {}, {}, {}};
    const dds_entity_t topic = dds_create_topic(participant_.handle(), descriptor, dds_topic.c_str(), nullptr, nullptr);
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
    topics_.push_back(std::move(t));
  };
  auto typed = [&]<class M>(const std::string& dds_topic, const QosProfile& offered, FleetTopicKind kind, int robot) {
    add(detail::TypeSupport<M>::descriptor(), ros_type_name<M>(), dds_topic, offered, kind, robot);
  };
  using K = FleetTopicKind;
  if (options.clock) typed.operator()<wire::Clock>(TopicNames::clock(), QosProfile::publish_default(), K::clock, -1);
  typed.operator()<wire::Odometry>(TopicNames::leader_odom(), QosProfile::publish_default(), K::odometry, 0);
  for (const int id : robot_ids) {
    robot_odometry_.push_back(topics_.size());
    if (pose_is_stamped(id)) typed.operator()<wire::PoseStamped>(names.odom(id), QosProfile::publish_default(), K::odometry, id);
    else typed.operator()<wire::Odometry>(names.odom(id), QosProfile::publish_default(), K::odometry, id);
  }
  typed.operator()<wire::Origin>(TopicNames::origin(), QosProfile::origin(), K::origin, -1);
  typed.operator()<wire::Broadcast>(TopicNames::leader_broadcast(), QosProfile::broadcast(), K::broadcast, 0);
  for (const int id : robot_ids) {
    if (cmd_vel_type(id) == CmdVelType::twist)
      typed.operator()<wire::Twist>(names.cmd_vel(id), QosProfile::publish_default(), K::cmd_vel, id);
    else
      typed.operator()<wire::TwistStamped>(names.cmd_vel(id), QosProfile::publish_default(), K::cmd_vel, id);
    typed.operator()<wire::Broadcast>(names.broadcast(id), QosProfile::broadcast(), K::broadcast, id);
    if (options.ready) typed.operator()<wire::Ready>(names.ready(id), QosProfile::ready(), K::ready, id);
    if (options.started) typed.operator()<wire::Ready>(names.started(id), QosProfile::started(), K::started, id);
  }
  if (options.tf) {
    add(&tf2_msgs_msg_dds__TFMessage__desc, ros_type_name<wire::TFMessage>(), TopicNames::tf(), QosProfile::tf(), K::tf, -1);
    add(&tf2_msgs_msg_dds__TFMessage__desc, ros_type_name<wire::TFMessage>(), TopicNames::tf_static(),
        QosProfile::tf_static(), K::tf_static, -1);
  }
  waitset_ = Entity(checked(dds_create_waitset(participant_.handle()), "cannot create a DDS waitset"));
  for (std::size_t i = 0; i < topics_.size(); ++i)
    checked(dds_waitset_attach(waitset_.get(), topics_[i].condition.get(), static_cast<dds_attach_t>(i)),
            "cannot attach to a DDS waitset");
  triggered_.resize(topics_.size());
}

std::size_t FleetTopicReaders::robot_odometry_matched() const {
  std::size_t n = 0;
  for (const std::size_t i : robot_odometry_) {
    dds_subscription_matched_status_t s{};
    if (dds_get_subscription_matched_status(topics_[i].reader.get(), &s) >= 0 && s.current_count > 0) ++n;
  }
  return n;
}

const std::vector<std::size_t>& FleetTopicReaders::wait(std::int64_t timeout_ns) {
  const dds_return_t n = dds_waitset_wait(waitset_.get(), triggered_.data(), triggered_.size(), timeout_ns);
  if (n < 0) throw DdsError("cannot wait on a DDS waitset", n);
  ready_.clear();
  for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < triggered_.size(); ++i)
    ready_.push_back(static_cast<std::size_t>(triggered_[static_cast<std::size_t>(i)]));
  std::sort(ready_.begin(), ready_.end());  // topic order, as take_all
  return ready_;
}

void FleetTopicReaders::take_all(const Sink& sink) {
  for (std::size_t ti = 0; ti < topics_.size(); ++ti) take_topic(ti, sink);
}

void FleetTopicReaders::take(const std::vector<std::size_t>& which, const Sink& sink) {
  for (const std::size_t ti : which) take_topic(ti, sink);
}

void FleetTopicReaders::take_topic(std::size_t ti, const Sink& sink) {
  constexpr std::size_t kBatch = 64;
  {
    const FleetTopic& t = topics_[ti];
    for (;;) {
      ddsi_serdata* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_takecdr(t.reader.get(), samples, kBatch, infos, DDS_ANY_STATE);
      if (n < 0) throw DdsError("cannot take from " + t.dds_topic, n);
      const std::int64_t taken_ns = system_now_ns();
      for (dds_return_t i = 0; i < n; ++i) {
        const bool valid = infos[i].valid_data;
        if (valid) {
          bytes_.resize(ddsi_serdata_size(samples[i]));
          ddsi_serdata_to_ser(samples[i], 0, bytes_.size(), bytes_.data());
        }
        ddsi_serdata_unref(samples[i]);
        if (valid) sink(ti, bytes_, infos[i].source_timestamp, taken_ns, infos[i].publication_handle);
      }
      if (static_cast<std::size_t>(n) < kBatch) break;
    }
  }
}

}  // namespace cotrack::runtime
