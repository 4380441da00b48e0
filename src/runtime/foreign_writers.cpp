#include "cotrack/runtime/foreign_writers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <utility>

#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "serialized_take.hpp"

namespace cotrack::runtime {
namespace {

std::array<std::uint8_t, 12> prefix_of(const Guid& g) {
  std::array<std::uint8_t, 12> p{};
  std::copy(g.begin(), g.begin() + 12, p.begin());
  return p;
}

Guid guid_of_dds(const dds_guid_t& g) {
  Guid out{};
  static_assert(sizeof g.v == 16);
  std::memcpy(out.data(), g.v, 16);
  return out;
}

/// ros_discovery_info's XCDR1 bytes (encapsulation header first) → the participant's GUID and
/// its nodes' writers; nothing for anything malformed. Read by hand, bounded at every step,
/// as every sample cotrack takes (runtime/cdr.hpp: not Cyclone's deserializer).
class PeiParser {
 public:
  PeiParser(const std::uint8_t* data, std::size_t size, std::size_t gid_size)
      : data_(data), size_(size), gid_size_(gid_size) {}

  std::optional<std::pair<Guid, GraphEntry>> parse() {
    if (size_ < 4 || data_[0] != 0 || (data_[1] != 0 && data_[1] != 1)) return std::nullopt;
    little_ = data_[1] == 1;
    base_ = 4;
    pos_ = 4;
    Guid participant{};
    if (!gid(participant)) return std::nullopt;
    std::uint32_t nodes = 0;
    if (!u32(nodes) || nodes > 100000) return std::nullopt;
    GraphEntry entry;
    for (std::uint32_t n = 0; n < nodes; ++n) {
      std::string ns, name;
      if (!string(ns) || !string(name)) return std::nullopt;
      std::uint32_t readers = 0, writers = 0;
      if (!u32(readers) || !skip(static_cast<std::size_t>(readers) * gid_size_)) return std::nullopt;
      if (!u32(writers)) return std::nullopt;
      std::vector<Guid>& out = entry.writers_by_node[node_full_name(ns, name)];
      for (std::uint32_t w = 0; w < writers; ++w) {
        Guid g{};
        if (!gid(g)) return std::nullopt;
        out.push_back(g);
      }
    }
    return std::make_pair(participant, std::move(entry));
  }

  static std::string node_full_name(const std::string& ns, const std::string& name) {
    return ns.empty() || ns.back() == '/' ? ns + name : ns + "/" + name;
  }

 private:
  bool skip(std::size_t n) {
    if (n > size_ - pos_) return false;
    pos_ += n;
    return true;
  }
  bool align4() {
    const std::size_t off = (pos_ - base_) % 4;
    return off == 0 || skip(4 - off);
  }
  bool u32(std::uint32_t& v) {
    if (!align4() || size_ - pos_ < 4) return false;
    const std::uint8_t* p = data_ + pos_;
    v = little_ ? (p[0] | p[1] << 8 | p[2] << 16 | static_cast<std::uint32_t>(p[3]) << 24)
                : (static_cast<std::uint32_t>(p[0]) << 24 | p[1] << 16 | p[2] << 8 | p[3]);
    pos_ += 4;
    return true;
  }
  bool string(std::string& s) {
    std::uint32_t n = 0;
    if (!u32(n) || n == 0 || n > size_ - pos_) return false;  // CDR strings count their NUL
    s.assign(reinterpret_cast<const char*>(data_ + pos_), n - 1);
    pos_ += n;
    return true;
  }
  bool gid(Guid& g) {
    if (gid_size_ > size_ - pos_) return false;  // char[16] or char[24]: no alignment
    std::memcpy(g.data(), data_ + pos_, 16);
    pos_ += gid_size_;
    return true;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t gid_size_;
  std::size_t base_ = 0, pos_ = 0;
  bool little_ = true;
};

}  // namespace

std::string guid_text(const Guid& g) {
  std::string out;
  for (std::size_t i = 0; i < 16; ++i) {
    if (i == 12) out += ':';
    out += fmt::format("{:02x}", g[i]);
  }
  return out;
}

const char* verdict_name(WriterVerdict v) noexcept {
  switch (v) {
    case WriterVerdict::undecided: return "undecided";
    case WriterVerdict::expected: return "expected";
    case WriterVerdict::presumed: return "presumed";
    case WriterVerdict::foreign: return "foreign";
  }
  return "?";
}

double watch_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string foreign_writer_line(const ForeignWriter& f) {
  return fmt::format("foreign writer on {}: {} (participant {}): {}", f.topic, guid_text(f.writer),
                     guid_text(f.participant), f.why);
}

void ForeignWriterClassifier::watch(const std::string& topic, int robot, std::string owner_node, WatchedKind kind) {
  Topic& t = topics_[topic];
  t.robot = robot;
  t.owner = std::move(owner_node);
  t.kind = kind;
}

void ForeignWriterClassifier::on_graph(const Guid& participant, GraphEntry entry) {
  graph_[prefix_of(participant)] = std::move(entry);
}

void ForeignWriterClassifier::on_matched(const std::string& topic, const Guid& writer, const Guid& participant,
                                         double now_s) {
  const auto it = topics_.find(topic);
  if (it == topics_.end()) return;
  for (Writer& w : it->second.writers)
    if (w.guid == writer) {
      if (!w.matched) w.matched = true, w.order = next_order_++;
      return;
    }
  it->second.writers.push_back({writer, participant, now_s, next_order_++, true, WriterVerdict::undecided});
}

void ForeignWriterClassifier::on_unmatched(const std::string& topic, const Guid& writer) {
  const auto it = topics_.find(topic);
  if (it == topics_.end()) return;
  for (Writer& w : it->second.writers)
    if (w.guid == writer) w.matched = false;
}

std::optional<bool> ForeignWriterClassifier::listed(const Topic& t, const Writer& w) const {
  const auto g = graph_.find(prefix_of(w.participant));
  if (g == graph_.end()) return std::nullopt;
  const auto node = g->second.writers_by_node.find(t.owner);
  if (node == g->second.writers_by_node.end()) return false;
  return std::find(node->second.begin(), node->second.end(), w.guid) != node->second.end();
}

WriterVerdict ForeignWriterClassifier::decide(const Topic& t, const Writer& w, double now_s, std::string* why) const {
  const std::optional<bool> in_graph = listed(t, w);
  if (in_graph.value_or(false)) return WriterVerdict::expected;
  if (now_s - w.matched_s < grace_s_) return WriterVerdict::undecided;
  if (in_graph) {  // its participant says what it hosts, and this writer is not the owner's
    *why = fmt::format("its participant's ros_discovery_info does not list it under {}", t.owner);
    return WriterVerdict::foreign;
  }
  if (t.kind == WatchedKind::broadcast) {
    *why = fmt::format("not in ros_discovery_info (a bare DDS writer), not {}", t.owner);
    return WriterVerdict::foreign;
  }
  // cmd_vel without ros_discovery_info: alone it may be the base's only driver; a second one is not.
  for (const Writer& other : t.writers)
    if (other.matched && other.guid != w.guid &&
        (other.order < w.order || other.verdict == WriterVerdict::expected || listed(t, other).value_or(false))) {
      *why = fmt::format("a second writer (not in ros_discovery_info, a bare DDS writer), not {}", t.owner);
      return WriterVerdict::foreign;
    }
  return WriterVerdict::presumed;
}

std::vector<ForeignWriter> ForeignWriterClassifier::update(double now_s) {
  std::vector<ForeignWriter> out;
  for (auto& [name, t] : topics_)
    for (Writer& w : t.writers) {
      if (w.verdict == WriterVerdict::foreign) continue;  // said once
      std::string why;
      const WriterVerdict v = decide(t, w, now_s, &why);
      // A presumed writer stays so while it is alone; one that came second is decided again.
      w.verdict = v;
      if (v == WriterVerdict::foreign) {
        ++found_;
        out.push_back({name, w.guid, w.participant, why, t.robot});
      }
    }
  return out;
}

WriterVerdict ForeignWriterClassifier::verdict(const std::string& topic, const Guid& writer) const {
  const auto it = topics_.find(topic);
  if (it == topics_.end()) return WriterVerdict::undecided;
  for (const Writer& w : it->second.writers)
    if (w.guid == writer) return w.verdict;
  return WriterVerdict::undecided;
}

bool ForeignWriterClassifier::accepts(const std::string& topic, const Guid& writer) const {
  const auto it = topics_.find(topic);
  if (it == topics_.end()) return true;
  const Topic& t = it->second;
  // Only the owner's writers, as ros_discovery_info lists them now (perhaps since the last
  // update()): a presumed or undecided one is not expected.
  for (const Writer& w : t.writers)
    if (w.guid == writer) return w.verdict != WriterVerdict::foreign && listed(t, w).value_or(false);
  return false;
}

ForeignWriterWatch::ForeignWriterWatch(const Participant& p, double grace_s)
    : gid_size_(gid_size(p.ros_distro())), classifier_(grace_s) {
  const std::string name = TopicNames::discovery();
  const dds_entity_t t = dds_create_topic(p.handle(), discovery_descriptor(p.ros_distro()), name.c_str(), nullptr, nullptr);
  refuse_if_not_allowed(t, p, "subscribe", name);
  if (t < 0) throw DdsError("cannot create DDS topic " + name, t);
  topic_ = Entity(t);
  // Reliable and transient-local as its writers (rmw_dds_common): a late reader still gets each
  // participant's newest. Keyless, so one history for every participant: deep enough for all.
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1000);
  const dds_entity_t r = dds_create_reader(p.handle(), topic_.get(), q, nullptr);
  dds_delete_qos(q);
  refuse_if_not_allowed(r, p, "subscribe", name);
  if (r < 0) throw DdsError("cannot create a DDS reader on " + name, r);
  reader_ = Entity(r);
}

ForeignWriterWatch::~ForeignWriterWatch() = default;

void ForeignWriterWatch::watch(dds_entity_t reader, const std::string& topic, int robot, const std::string& owner_node,
                               WatchedKind kind) {
  classifier_.watch(topic, robot, owner_node, kind);
  watched_.push_back({reader, topic, {}});
}

void ForeignWriterWatch::take_graph() {
  // A sample that does not parse (another distro's Gid size, a malformed one) is no graph.
  while (detail::take_serialized_batch(reader_.get(), [&](const unsigned char* data, std::size_t size, const dds_sample_info_t&) {
           if (auto pei = PeiParser(data, size, gid_size_).parse()) classifier_.on_graph(pei->first, std::move(pei->second));
         }) == detail::kSerializedBatch) {
  }
}

std::optional<Guid> ForeignWriterWatch::writer_of(Watched& w, std::uint64_t handle, double now_s) {
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(w.reader, handle);
  if (!e) return std::nullopt;
  const Guid writer = guid_of_dds(e->key), participant = guid_of_dds(e->participant_key);
  dds_builtintopic_free_endpoint(e);
  w.handles[handle] = writer;
  classifier_.on_matched(w.topic, writer, participant, now_s);
  return writer;
}

void ForeignWriterWatch::look(double now_s) {
  last_look_s_ = now_s;
  take_graph();
  std::vector<dds_instance_handle_t> handles(64);
  for (Watched& w : watched_) {
    dds_return_t n;
    while ((n = dds_get_matched_publications(w.reader, handles.data(), handles.size())) > 0 &&
           static_cast<std::size_t>(n) > handles.size())
      handles.resize(static_cast<std::size_t>(n));
    const std::size_t count = n > 0 ? static_cast<std::size_t>(n) : 0;
    std::vector<std::uint64_t> now_matched(handles.begin(), handles.begin() + static_cast<std::ptrdiff_t>(count));
    for (auto it = w.handles.begin(); it != w.handles.end();) {
      if (std::find(now_matched.begin(), now_matched.end(), it->first) == now_matched.end()) {
        classifier_.on_unmatched(w.topic, it->second);
        it = w.handles.erase(it);
      } else {
        ++it;
      }
    }
    for (const std::uint64_t h : now_matched)
      if (!w.handles.count(h)) writer_of(w, h, now_s);
  }
  for (ForeignWriter& f : classifier_.update(now_s)) found_.push_back(std::move(f));
}

std::vector<ForeignWriter> ForeignWriterWatch::poll(bool force) {
  const double now = watch_now_s();
  if (force || now - last_look_s_ >= poll_every_s) look(now);
  return std::exchange(found_, {});
}

bool ForeignWriterWatch::accepts(dds_entity_t reader, std::uint64_t publication_handle) {
  for (Watched& w : watched_) {
    if (w.reader != reader) continue;
    const auto it = w.handles.find(publication_handle);
    if (it != w.handles.end()) return classifier_.accepts(w.topic, it->second);
    // Not seen yet: asked of DDS now (and its participant's graph read), then judged.
    take_graph();
    const std::optional<Guid> g = writer_of(w, publication_handle, watch_now_s());
    return g ? classifier_.accepts(w.topic, *g) : false;
  }
  return true;
}

}  // namespace cotrack::runtime
