#pragma once
// Foreign writers: who writes on the topics a cotrack process reads, and whether the fleet
// expects them (docs/security.md, "Foreign writers").
//
// On an open DDS domain anyone may write on rt/robot3/cmd_vel or rt/robot2/cotrack/broadcast
// (issue 22 measured a fleet taken 15.9 m off its path); under DDS Security only the
// keystore's enclaves may, but an enclave may still be misused. Every cotrack process that
// reads those topics — the nodes, the plant, `cotrack monitor` — watches the writers DDS
// matched with its readers (their GUIDs, and their participants'), and every participant's
// ros_discovery_info (runtime/ros_graph.hpp: the nodes it hosts, with its writers' GIDs).
//
// Each watched topic has an owner: robot I's node `<ns>/cotrack_node` for rt/<ns>/cmd_vel and
// rt/<ns>/cotrack/broadcast, `/cotrack_leader` for the leader's broadcast. A writer is
//
//   expected   its participant's ros_discovery_info lists it under the owner node;
//   foreign    its participant's ros_discovery_info does not list it under the owner (a ROS 2
//              node or another cotrack process), or it has none after `grace_s` of wall time
//              (a bare DDS program) — on a broadcast topic always, on a cmd_vel topic when it
//              is a second writer (another was matched before it and still is);
//   presumed   alone on a cmd_vel topic without ros_discovery_info after the grace: a base
//              may be driven by one bare-DDS program, as before this watch existed;
//   undecided  within the grace, its participant's ros_discovery_info not yet heard (it is
//              published just after the endpoints are made, so a legitimate writer is seldom
//              undecided for more than a few ms).
//
// A writer found foreign is said once (one line: topic, writer GUID, why) and counted. With
// `runtime.accept_foreign: false` a reader also drops the samples of every writer that is not
// expected (accepts()): only the owner node's, as ros_discovery_info lists it, are taken — a
// presumed or undecided writer's are not. cotrack's processes publish their ros_discovery_info
// just after making their endpoints, seconds before their first broadcast or command, and a
// ROS 2 node does so too; a base driven by a bare DDS program needs the default.
//
// ForeignWriterClassifier is the rule, pure (no DDS, tested alone); ForeignWriterWatch feeds it
// from a participant's readers.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/runtime/dds.hpp"

namespace cotrack::runtime {

using Guid = std::array<std::uint8_t, 16>;
/// "0110ab…:000001c1": the 12-byte prefix and the entity id, in hex.
std::string guid_text(const Guid& g);

enum class WriterVerdict { undecided, expected, presumed, foreign };
const char* verdict_name(WriterVerdict v) noexcept;

/// A kind of watched topic: on cmd_vel one unlisted writer alone is presumed, on a broadcast none is.
enum class WatchedKind { cmd_vel, broadcast };

/// One writer found foreign.
struct ForeignWriter {
  std::string topic;
  Guid writer{};
  Guid participant{};
  std::string why;
  int robot = 0;  ///< the watched topic's robot (0: the leader)
};

/// What one participant's ros_discovery_info says: per node (its full name, e.g.
/// "/robot3/cotrack_node"), the GUIDs of its writers.
struct GraphEntry {
  std::map<std::string, std::vector<Guid>> writers_by_node;
};

class ForeignWriterClassifier {
 public:
  explicit ForeignWriterClassifier(double grace_s = kDefaultGraceS) : grace_s_(grace_s) {}
  static constexpr double kDefaultGraceS = 1.0;

  /// Topic `topic` (of robot `robot`, 0 the leader) is watched; its owner node's full name.
  void watch(const std::string& topic, int robot, std::string owner_node, WatchedKind kind);
  /// A participant's ros_discovery_info (the newest replaces the last), by its GUID.
  void on_graph(const Guid& participant, GraphEntry entry);
  /// DDS matched `writer` (of `participant`) on `topic` at wall time `now_s`. Again: nothing.
  void on_matched(const std::string& topic, const Guid& writer, const Guid& participant, double now_s);
  /// The writer is no longer matched (its process ended or lost its lease).
  void on_unmatched(const std::string& topic, const Guid& writer);
  /// Decides what it can at `now_s`; returns the writers found foreign since the last call.
  std::vector<ForeignWriter> update(double now_s);

  WriterVerdict verdict(const std::string& topic, const Guid& writer) const;
  /// Under accept_foreign: false, whether a sample of `writer` on `topic` is taken: it is
  /// expected (listed under the owner), now.
  bool accepts(const std::string& topic, const Guid& writer) const;
  /// Writers found foreign so far (each once).
  std::uint64_t found() const noexcept { return found_; }

 private:
  struct Writer {
    Guid guid{};
    Guid participant{};
    double matched_s = 0.0;
    std::uint64_t order = 0;  // when it was matched, among all writers
    bool matched = true;
    WriterVerdict verdict = WriterVerdict::undecided;
  };
  struct Topic {
    int robot = 0;
    std::string owner;
    WatchedKind kind = WatchedKind::broadcast;
    std::vector<Writer> writers;
  };
  /// The participant's ros_discovery_info lists `w` under the topic's owner: yes, no, not heard.
  std::optional<bool> listed(const Topic& t, const Writer& w) const;
  WriterVerdict decide(const Topic& t, const Writer& w, double now_s, std::string* why) const;

  double grace_s_;
  std::map<std::string, Topic> topics_;
  std::map<std::array<std::uint8_t, 12>, GraphEntry> graph_;
  std::uint64_t next_order_ = 0;
  std::uint64_t found_ = 0;
};

/// The DDS side: a participant's watched readers and a reader of ros_discovery_info (in the
/// participant's distro's layout). poll() looks at most every `poll_every_s` of wall time
/// (a look asks DDS for each reader's matched writers), accepts() at once for a writer not seen
/// yet (its sample may come before the next look).
class ForeignWriterWatch {
 public:
  explicit ForeignWriterWatch(const Participant& participant, double grace_s = ForeignWriterClassifier::kDefaultGraceS);
  ~ForeignWriterWatch();
  ForeignWriterWatch(const ForeignWriterWatch&) = delete;
  ForeignWriterWatch& operator=(const ForeignWriterWatch&) = delete;

  /// Watches DDS reader `reader` on `topic` (robot `robot`, 0 the leader), owned by `owner_node`.
  void watch(dds_entity_t reader, const std::string& topic, int robot, const std::string& owner_node, WatchedKind kind);
  /// Looks (if poll_every_s passed since the last look, or `force`) and returns the writers
  /// found foreign since.
  std::vector<ForeignWriter> poll(bool force = false);
  /// Whether the sample of publication `publication_handle` on `reader` is taken under
  /// accept_foreign: false.
  bool accepts(dds_entity_t reader, std::uint64_t publication_handle);
  std::uint64_t found() const noexcept { return classifier_.found(); }
  /// The discovery reader's DDS handle (for runtime/ros_graph.hpp).
  dds_entity_t discovery_reader() const noexcept { return reader_.get(); }

  static constexpr double poll_every_s = 0.1;

 private:
  struct Watched {
    dds_entity_t reader;
    std::string topic;
    std::map<std::uint64_t, Guid> handles;  // matched publication handle → writer GUID
  };
  void take_graph();
  void look(double now_s);
  /// The writer of `handle` on `w`, asked of DDS (and told to the classifier); nothing if DDS
  /// no longer knows it.
  std::optional<Guid> writer_of(Watched& w, std::uint64_t handle, double now_s);

  std::size_t gid_size_;
  Entity topic_;
  Entity reader_;
  std::vector<Watched> watched_;
  ForeignWriterClassifier classifier_;
  double last_look_s_ = -1e300;
  std::vector<ForeignWriter> found_;
};

/// The line a process says for a foreign writer (prefixed by the process's name).
std::string foreign_writer_line(const ForeignWriter& f);

/// Wall seconds (steady clock), the watch's time base.
double watch_now_s();

}  // namespace cotrack::runtime
