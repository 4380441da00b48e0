#include "cotrack/runtime/tf.hpp"

#include <cstring>
#include <vector>

#include "cotrack/runtime/conversions.hpp"
#include "type_support.hpp"

namespace cotrack::runtime {

RobotFrames robot_frames(const TopicNames& topics, int robot) {
  std::string ns = topics.ros_namespace(robot);
  if (!ns.empty() && ns.front() == '/') ns.erase(0, 1);
  return {ns + "/odom", ns + "/base_link"};
}

wire::TransformStamped planar_transform(const Pose& pose, wire::Time stamp, std::string parent, std::string child) {
  wire::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = std::move(parent);
  t.child_frame_id = std::move(child);
  t.transform.translation = {pose.x, pose.y, 0.0};
  t.transform.rotation = quaternion_from_yaw(pose.theta);
  return t;
}

TfWriter::TfWriter(const Participant& participant, Kind kind)
    : topic_name_(kind == Kind::static_ ? TopicNames::tf_static() : TopicNames::tf()) {
  const dds_entity_t t =
      dds_create_topic(participant.handle(), &tf2_msgs_msg_dds__TFMessage__desc, topic_name_.c_str(), nullptr, nullptr);
  refuse_if_not_allowed(t, participant, "publish or subscribe", topic_name_);
  if (t < 0) throw DdsError("cannot create DDS topic " + topic_name_, t);
  topic_ = Entity(t);
  const QosProfile p = kind == Kind::static_ ? QosProfile::tf_static() : QosProfile::tf();
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, p.durability == QosProfile::Durability::transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                               : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, p.depth);
  const dds_entity_t w = dds_create_writer(participant.handle(), topic_.get(), q, nullptr);
  dds_delete_qos(q);
  refuse_if_not_allowed(w, participant, "publish", topic_name_);
  if (w < 0) throw DdsError("cannot create a DDS writer on " + topic_name_, w);
  writer_ = Entity(w);
}

TfWriter::~TfWriter() = default;

void TfWriter::write(const wire::TFMessage& m) {
  const detail::TfMessageC c(m);  // points into m for this one write
  const dds_return_t rc = dds_write(writer_.get(), &c.get());
  if (rc < 0) throw DdsError("cannot write on " + topic_name_, rc);
}

std::uint32_t TfWriter::matched_readers() const {
  dds_publication_matched_status_t s{};
  if (dds_get_publication_matched_status(writer_.get(), &s) < 0) return 0;
  return s.current_count;
}

}  // namespace cotrack::runtime
