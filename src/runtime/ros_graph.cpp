#include "cotrack/runtime/ros_graph.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/runtime/domain.hpp"
#include "rmw_dds_common/humble/ParticipantEntitiesInfo.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"

namespace cotrack::runtime {
namespace {

constexpr const char* kTypeName = "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";

/// Humble's layout under ROS 2's type name: idlc's descriptor of the renamed module
/// (idl/rmw_dds_common/humble/Gid.idl says why), its name replaced. Only the name is compared
/// when endpoints match (no type information, idlc -t); the ops describe the 24-byte Gid.
const dds_topic_descriptor_t* humble_descriptor() {
  static const dds_topic_descriptor_t d = [] {
    dds_topic_descriptor_t copy = rmw_dds_common_humble_msg_dds__ParticipantEntitiesInfo__desc;
    copy.m_typename = kTypeName;
    return copy;
  }();
  return &d;
}

/// The C sample of `info` in the layout of one distro (PEI: idlc's ParticipantEntitiesInfo_
/// of Jazzy or Humble), with storage that lives as long as this object.
template <class PEI>
class CInfo {
  using NEI = std::remove_pointer_t<decltype(PEI{}.node_entities_info_seq._buffer)>;
  using GidC = std::remove_pointer_t<decltype(NEI{}.reader_gid_seq._buffer)>;

 public:
  explicit CInfo(const wire::ParticipantEntitiesInfo& info) : nodes_(info.node_entities_info_seq.size()) {
    std::memset(&c_, 0, sizeof c_);
    copy_gid(info.gid, c_.gid);
    gids_.resize(nodes_.size() * 2);
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      const wire::NodeEntitiesInfo& w = info.node_entities_info_seq[n];
      NEI& c = nodes_[n];
      std::memset(&c, 0, sizeof c);
      copy_name(w.node_namespace, c.node_namespace);
      copy_name(w.node_name, c.node_name);
      fill(w.reader_gid_seq, gids_[2 * n], c.reader_gid_seq);
      fill(w.writer_gid_seq, gids_[2 * n + 1], c.writer_gid_seq);
    }
    c_.node_entities_info_seq._length = c_.node_entities_info_seq._maximum = static_cast<std::uint32_t>(nodes_.size());
    c_.node_entities_info_seq._buffer = nodes_.data();
    c_.node_entities_info_seq._release = false;
  }
  const PEI* get() const noexcept { return &c_; }

 private:
  static void copy_gid(const wire::Gid& w, GidC& c) {
    std::memset(c.data, 0, sizeof c.data);
    std::memcpy(c.data, w.data.data(), std::min(w.data.size(), sizeof c.data));
  }
  template <std::size_t N>
  static void copy_name(const std::string& s, char (&out)[N]) {
    // string<256>: the names are ROS names, far shorter (checked in add_node).
    const std::size_t n = std::min(s.size(), N - 1);
    std::memcpy(out, s.data(), n);
    out[n] = '\0';
  }
  template <class Seq>
  static void fill(const std::vector<wire::Gid>& w, std::vector<GidC>& storage, Seq& seq) {
    storage.resize(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) copy_gid(w[i], storage[i]);
    seq._length = seq._maximum = static_cast<std::uint32_t>(storage.size());
    seq._buffer = storage.empty() ? nullptr : storage.data();
    seq._release = false;
  }

  PEI c_;
  std::vector<NEI> nodes_;
  std::vector<std::vector<GidC>> gids_;
};

}  // namespace

RosDistro parse_ros_distro(std::string_view text, const char* source) {
  if (text == "jazzy") return RosDistro::jazzy;
  if (text == "humble") return RosDistro::humble;
  throw InputError({source, 0, ""}, "expected jazzy or humble, got '" + std::string(text) + "'");
}

const char* ros_distro_name(RosDistro d) noexcept { return d == RosDistro::humble ? "humble" : "jazzy"; }

std::size_t gid_size(RosDistro d) noexcept { return d == RosDistro::humble ? 24 : 16; }

std::array<std::uint8_t, 16> guid_of(dds_entity_t entity) {
  dds_guid_t g;
  const dds_return_t rc = dds_get_guid(entity, &g);
  if (rc < 0) throw DdsError("cannot read a DDS entity's GUID", rc);
  std::array<std::uint8_t, 16> out{};
  static_assert(sizeof g.v == 16);
  std::memcpy(out.data(), g.v, 16);
  return out;
}

wire::Gid gid_of(const std::array<std::uint8_t, 16>& guid, RosDistro d) {
  wire::Gid gid;
  gid.data.assign(gid_size(d), 0);
  std::copy(guid.begin(), guid.end(), gid.data.begin());
  return gid;
}

const dds_topic_descriptor_t* discovery_descriptor(RosDistro d) {
  return d == RosDistro::humble ? humble_descriptor() : &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc;
}

RosGraph::RosGraph(const Participant& participant) : distro_(participant.ros_distro()) {
  const dds_topic_descriptor_t* desc = discovery_descriptor(distro_);
  const std::string name = TopicNames::discovery();
  const dds_entity_t t = dds_create_topic(participant.handle(), desc, name.c_str(), nullptr, nullptr);
  refuse_if_not_allowed(t, participant, "publish or subscribe", name);
  if (t < 0) throw DdsError("cannot create DDS topic " + name, t);
  topic_ = Entity(t);
  const QosProfile p = QosProfile::discovery();
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, p.depth);
  const dds_entity_t w = dds_create_writer(participant.handle(), topic_.get(), q, nullptr);
  dds_delete_qos(q);
  refuse_if_not_allowed(w, participant, "publish", name);
  if (w < 0) throw DdsError("cannot create a DDS writer on " + name, w);
  writer_ = Entity(w);
  info_.gid = gid_of(guid_of(participant.handle()), distro_);
}

RosGraph::~RosGraph() = default;

std::size_t RosGraph::add_node(std::string node_namespace, std::string node_name) {
  if (node_namespace.size() > 256 || node_name.size() > 256)
    throw std::invalid_argument("a ROS node name or namespace longer than 256 characters");
  info_.node_entities_info_seq.push_back({std::move(node_namespace), std::move(node_name), {}, {}});
  changed_ = true;
  return info_.node_entities_info_seq.size() - 1;
}

void RosGraph::add_reader(std::size_t node, dds_entity_t entity) {
  info_.node_entities_info_seq.at(node).reader_gid_seq.push_back(gid_of(guid_of(entity), distro_));
  changed_ = true;
}

void RosGraph::add_writer(std::size_t node, dds_entity_t entity) {
  info_.node_entities_info_seq.at(node).writer_gid_seq.push_back(gid_of(guid_of(entity), distro_));
  changed_ = true;
}

void RosGraph::publish() {
  if (!changed_) return;
  dds_return_t rc;
  if (distro_ == RosDistro::humble) {
    const CInfo<rmw_dds_common_humble_msg_dds__ParticipantEntitiesInfo_> c(info_);
    rc = dds_write(writer_.get(), c.get());
  } else {
    const CInfo<rmw_dds_common_msg_dds__ParticipantEntitiesInfo_> c(info_);
    rc = dds_write(writer_.get(), c.get());
  }
  if (rc < 0) throw DdsError("cannot write on " + TopicNames::discovery(), rc);
  changed_ = false;
}

}  // namespace cotrack::runtime
