#pragma once
// The binding of each wire message to idlc's C type and topic descriptor (private to the
// runtime: the generated headers live in the build tree).
//
// to_c fills a C struct whose strings point into the C++ message (valid for one write);
// from_c copies a received C struct into a C++ message.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "cotrack/runtime/wire.hpp"
#include "cotrack_msgs/msg/Broadcast.h"
#include "cotrack_msgs/msg/Origin.h"
#include "cotrack_msgs/msg/Ready.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/Twist.h"
#include "geometry_msgs/msg/TwistStamped.h"
#include "nav_msgs/msg/Odometry.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "std_msgs/msg/Header.h"
#include "tf2_msgs/msg/TFMessage.h"

namespace cotrack::runtime::detail {

inline char* c_string(const std::string& s) { return const_cast<char*>(s.c_str()); }
inline std::string cpp_string(const char* s) { return s ? std::string(s) : std::string(); }

inline builtin_interfaces_msg_dds__Time_ to_c(const wire::Time& t) { return {t.sec, t.nanosec}; }
inline wire::Time from_c(const builtin_interfaces_msg_dds__Time_& t) { return {t.sec, t.nanosec}; }

inline std_msgs_msg_dds__Header_ to_c(const wire::Header& h) { return {to_c(h.stamp), c_string(h.frame_id)}; }
inline wire::Header from_c(const std_msgs_msg_dds__Header_& h) { return {from_c(h.stamp), cpp_string(h.frame_id)}; }

inline geometry_msgs_msg_dds__Vector3_ to_c(const wire::Vector3& v) { return {v.x, v.y, v.z}; }
inline wire::Vector3 from_c(const geometry_msgs_msg_dds__Vector3_& v) { return {v.x, v.y, v.z}; }

inline geometry_msgs_msg_dds__Twist_ to_c(const wire::Twist& t) { return {to_c(t.linear), to_c(t.angular)}; }
inline wire::Twist from_c(const geometry_msgs_msg_dds__Twist_& t) { return {from_c(t.linear), from_c(t.angular)}; }

inline geometry_msgs_msg_dds__TwistStamped_ to_c(const wire::TwistStamped& t) {
  return {to_c(t.header), to_c(t.twist)};
}
inline wire::TwistStamped from_c(const geometry_msgs_msg_dds__TwistStamped_& t) {
  return {from_c(t.header), from_c(t.twist)};
}

inline nav_msgs_msg_dds__Odometry_ to_c(const wire::Odometry& m) {
  nav_msgs_msg_dds__Odometry_ c{};
  c.header = to_c(m.header);
  c.child_frame_id = c_string(m.child_frame_id);
  const wire::Pose& p = m.pose.pose;
  c.pose.pose.position = {p.position.x, p.position.y, p.position.z};
  c.pose.pose.orientation = {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w};
  std::copy(m.pose.covariance.begin(), m.pose.covariance.end(), c.pose.covariance);
  c.twist.twist = to_c(m.twist.twist);
  std::copy(m.twist.covariance.begin(), m.twist.covariance.end(), c.twist.covariance);
  return c;
}
inline wire::Odometry from_c(const nav_msgs_msg_dds__Odometry_& c) {
  wire::Odometry m;
  m.header = from_c(c.header);
  m.child_frame_id = cpp_string(c.child_frame_id);
  const auto& p = c.pose.pose;
  m.pose.pose.position = {p.position.x, p.position.y, p.position.z};
  m.pose.pose.orientation = {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w};
  std::copy(std::begin(c.pose.covariance), std::end(c.pose.covariance), m.pose.covariance.begin());
  m.twist.twist = from_c(c.twist.twist);
  std::copy(std::begin(c.twist.covariance), std::end(c.twist.covariance), m.twist.covariance.begin());
  return m;
}

inline geometry_msgs_msg_dds__PoseStamped_ to_c(const wire::PoseStamped& m) {
  geometry_msgs_msg_dds__PoseStamped_ c{};
  c.header = to_c(m.header);
  c.pose.position = {m.pose.position.x, m.pose.position.y, m.pose.position.z};
  c.pose.orientation = {m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w};
  return c;
}
inline wire::PoseStamped from_c(const geometry_msgs_msg_dds__PoseStamped_& c) {
  wire::PoseStamped m;
  m.header = from_c(c.header);
  m.pose.position = {c.pose.position.x, c.pose.position.y, c.pose.position.z};
  m.pose.orientation = {c.pose.orientation.x, c.pose.orientation.y, c.pose.orientation.z, c.pose.orientation.w};
  return m;
}

inline rosgraph_msgs_msg_dds__Clock_ to_c(const wire::Clock& c) { return {to_c(c.clock)}; }
inline wire::Clock from_c(const rosgraph_msgs_msg_dds__Clock_& c) { return {from_c(c.clock)}; }

inline cotrack_msgs_msg_dds__Broadcast_ to_c(const wire::Broadcast& b) {
  return {to_c(b.header), b.robot_id, b.k, b.x, b.y, b.theta};
}
inline wire::Broadcast from_c(const cotrack_msgs_msg_dds__Broadcast_& b) {
  return {from_c(b.header), b.robot_id, b.k, b.x, b.y, b.theta};
}

inline cotrack_msgs_msg_dds__Ready_ to_c(const wire::Ready& r) {
  return {to_c(r.header), r.robot_id, to_c(r.until), r.commands};
}
inline wire::Ready from_c(const cotrack_msgs_msg_dds__Ready_& r) {
  return {from_c(r.header), r.robot_id, from_c(r.until), r.commands};
}

inline cotrack_msgs_msg_dds__Origin_ to_c(const wire::Origin& o) { return {to_c(o.stamp), o.clock}; }
inline wire::Origin from_c(const cotrack_msgs_msg_dds__Origin_& o) { return {from_c(o.stamp), o.clock}; }

/// Read only (TfWriter writes its own C sample: runtime/tf.cpp).
inline wire::TFMessage from_c(const tf2_msgs_msg_dds__TFMessage_& c) {
  wire::TFMessage m;
  for (std::uint32_t i = 0; i < c.transforms._length; ++i) {
    const geometry_msgs_msg_dds__TransformStamped_& t = c.transforms._buffer[i];
    wire::TransformStamped w;
    w.header = from_c(t.header);
    w.child_frame_id = cpp_string(t.child_frame_id);
    w.transform.translation = from_c(t.transform.translation);
    w.transform.rotation = {t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
                            t.transform.rotation.w};
    m.transforms.push_back(std::move(w));
  }
  return m;
}

/// A TFMessage as its C struct, whose sequence points into this object's own array and whose
/// strings point into `m` (both valid while this object lives: one write or one encode).
class TfMessageC {
 public:
  explicit TfMessageC(const wire::TFMessage& m) : items_(m.transforms.size()) {
    for (std::size_t i = 0; i < items_.size(); ++i) {
      const wire::TransformStamped& w = m.transforms[i];
      geometry_msgs_msg_dds__TransformStamped_& c = items_[i];
      c.header = to_c(w.header);
      c.child_frame_id = c_string(w.child_frame_id);
      c.transform.translation = to_c(w.transform.translation);
      c.transform.rotation = {w.transform.rotation.x, w.transform.rotation.y, w.transform.rotation.z,
                              w.transform.rotation.w};
    }
    c_.transforms._length = c_.transforms._maximum = static_cast<std::uint32_t>(items_.size());
    c_.transforms._buffer = items_.empty() ? nullptr : items_.data();
    c_.transforms._release = false;
  }
  TfMessageC(const TfMessageC&) = delete;
  TfMessageC& operator=(const TfMessageC&) = delete;
  const tf2_msgs_msg_dds__TFMessage_& get() const noexcept { return c_; }

 private:
  std::vector<geometry_msgs_msg_dds__TransformStamped_> items_;
  tf2_msgs_msg_dds__TFMessage_ c_{};
};

/// The C type and descriptor of each message.
template <class M> struct TypeSupport;
template <> struct TypeSupport<wire::Header> {
  using C = std_msgs_msg_dds__Header_;
  static const dds_topic_descriptor_t* descriptor() { return &std_msgs_msg_dds__Header__desc; }
};
template <> struct TypeSupport<wire::Twist> {
  using C = geometry_msgs_msg_dds__Twist_;
  static const dds_topic_descriptor_t* descriptor() { return &geometry_msgs_msg_dds__Twist__desc; }
};
template <> struct TypeSupport<wire::TwistStamped> {
  using C = geometry_msgs_msg_dds__TwistStamped_;
  static const dds_topic_descriptor_t* descriptor() { return &geometry_msgs_msg_dds__TwistStamped__desc; }
};
template <> struct TypeSupport<wire::Odometry> {
  using C = nav_msgs_msg_dds__Odometry_;
  static const dds_topic_descriptor_t* descriptor() { return &nav_msgs_msg_dds__Odometry__desc; }
};
template <> struct TypeSupport<wire::PoseStamped> {
  using C = geometry_msgs_msg_dds__PoseStamped_;
  static const dds_topic_descriptor_t* descriptor() { return &geometry_msgs_msg_dds__PoseStamped__desc; }
};
template <> struct TypeSupport<wire::TFMessage> {
  using C = tf2_msgs_msg_dds__TFMessage_;
  static const dds_topic_descriptor_t* descriptor() { return &tf2_msgs_msg_dds__TFMessage__desc; }
};
template <> struct TypeSupport<wire::Clock> {
  using C = rosgraph_msgs_msg_dds__Clock_;
  static const dds_topic_descriptor_t* descriptor() { return &rosgraph_msgs_msg_dds__Clock__desc; }
};
template <> struct TypeSupport<wire::Broadcast> {
  using C = cotrack_msgs_msg_dds__Broadcast_;
  static const dds_topic_descriptor_t* descriptor() { return &cotrack_msgs_msg_dds__Broadcast__desc; }
};

template <> struct TypeSupport<wire::Ready> {
  using C = cotrack_msgs_msg_dds__Ready_;
  static const dds_topic_descriptor_t* descriptor() { return &cotrack_msgs_msg_dds__Ready__desc; }
};

template <> struct TypeSupport<wire::Origin> {
  using C = cotrack_msgs_msg_dds__Origin_;
  static const dds_topic_descriptor_t* descriptor() { return &cotrack_msgs_msg_dds__Origin__desc; }
};

}  // namespace cotrack::runtime::detail
