#include "cotrack/runtime/ros_bindings.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>

#include "cotrack/error.hpp"
#include "cotrack/io/ros_names.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/tf.hpp"

namespace cotrack::runtime {

const char* pose_source_name(PoseSource s) noexcept {
  switch (s) {
    case PoseSource::odom: return "odom";
    case PoseSource::world: return "world";
    case PoseSource::pose: return "pose";
  }
  return "?";
}

std::string resolve_ros_name(std::string_view name, std::string_view ns, std::string_view node) {
  const std::string base = ns == "/" ? std::string() : std::string(ns);
  if (!name.empty() && name.front() == '/') return std::string(name);
  if (!name.empty() && name.front() == '~') return base + "/" + std::string(node) + std::string(name.substr(1));
  return base + "/" + std::string(name);
}

TopicNames RosBindings::topics() const {
  TopicNames t(robot_prefix);
  for (const RosBinding& b : robots) t.bind(b.robot, b.ros_namespace, b.cmd_vel_dds(), b.pose_dds());
  return t;
}

namespace {

/// Where an error about `key` of robot k's binding is told: the key's own line, else its
/// `ros` map's, else the fleet's `runtime.ros` key, else the command line's option.
SourceLocation located(const Scenario& s, std::size_t k, const std::string& key, const char* option) {
  const RosBindingSpec& own = s.robots[k].ros;
  const RosBindingSpec& fleet = s.runtime.ros.defaults;
  if (const SourceLocation* at = own.where(key)) return *at;
  if (const SourceLocation* at = fleet.where(key)) return *at;
  if (const SourceLocation* at = own.where("")) return {at->file, at->line, at->key + "." + key};
  return {option, 0, ""};
}

PoseSource parse_source(const std::string& s) {
  if (s == "world") return PoseSource::world;
  if (s == "pose") return PoseSource::pose;
  return PoseSource::odom;  // the reader accepted odom, world or pose only
}

}  // namespace

RosDistro fleet_distro(const Scenario& s, RosDistro command_line) {
  return s.runtime.ros.distro ? parse_ros_distro(*s.runtime.ros.distro, "runtime.ros.distro") : command_line;
}

RosBindings resolve_ros_bindings(const Scenario& s, const RosDefaults& d) {
  (void)TopicNames(d.robot_prefix);  // InputError (--robot-prefix) first
  RosBindings out;
  out.robot_prefix = d.robot_prefix;
  const RosFleetSpec& fleet = s.runtime.ros;
  out.distro = fleet_distro(s, d.distro);
  const RosBindingSpec& f = fleet.defaults;
  std::map<std::string, int> namespaces, topics, frames;  // → the robot that has it
  for (std::size_t k = 0; k < s.robots.size(); ++k) {
    const RosBindingSpec& r = s.robots[k].ros;
    RosBinding b;
    b.robot = s.robots[k].id;
    auto pick = [&](const std::optional<std::string>& own, const std::optional<std::string>& file,
                    std::string fallback) { return own ? *own : file ? *file : std::move(fallback); };
    std::string ns = r.ros_namespace.value_or(d.robot_prefix + std::to_string(b.robot));
    if (ns.front() != '/') ns.insert(0, "/");
    if (ns == "/")
      throw InputError(located(s, k, "namespace", "--robot-prefix"),
                       "a robot needs a namespace of its own, not the root '/'");
    b.ros_namespace = ns;
    const std::string plain = ns.substr(1);  // frames carry the namespace without its '/'
    b.cmd_vel_name = pick(r.cmd_vel_topic, f.cmd_vel_topic, "cmd_vel");
    b.cmd_vel_type = r.cmd_vel_type ? parse_cmd_vel_type(*r.cmd_vel_type)
                     : f.cmd_vel_type ? parse_cmd_vel_type(*f.cmd_vel_type)
                                      : d.cmd_vel;
    b.pose_source = parse_source(pick(r.pose_source, f.pose_source, "odom"));
    b.pose_name = pick(r.pose_topic, f.pose_topic, b.pose_source == PoseSource::pose ? "pose" : "odom");
    b.pose_frame = pick(r.pose_frame, f.pose_frame, b.pose_source == PoseSource::odom ? plain + "/odom" : kWorldFrame);
    b.base_frame = pick(r.base_frame, f.base_frame, plain + "/base_link");
    b.odom_origin = r.odom_origin;
    for (const auto& [key, name] : {std::pair<const char*, const std::string*>{"cmd_vel.topic", &b.cmd_vel_name},
                                    {"pose.topic", &b.pose_name}})
      if (name->front() == '~')
        throw InputError(located(s, k, key, "--robot-prefix"),
                         "'" + *name + "' is private to a node; a base's topic is relative to the robot's namespace "
                         "or absolute");
    b.cmd_vel_topic = resolve_ros_name(b.cmd_vel_name, ns, kNodeName);
    b.pose_topic = resolve_ros_name(b.pose_name, ns, kNodeName);
    if (b.odom_origin && b.pose_source != PoseSource::odom)
      throw InputError(located(s, k, "odom_origin", "--robot-prefix"),
                       std::string("odom_origin places an odometry frame in the world, but this robot's pose.source is ") +
                           pose_source_name(b.pose_source) + ": its poses are in the world frame already");
    if (b.base_frame == b.pose_frame)
      throw InputError(located(s, k, "base_frame", "--robot-prefix"),
                       "the base frame '" + b.base_frame + "' is also its pose frame");
    auto once = [&](std::map<std::string, int>& seen, const std::string& name, const char* key, const char* what) {
      const auto [it, fresh] = seen.emplace(name, b.robot);
      if (!fresh)
        throw InputError(located(s, k, key, "--robot-prefix"),
                         fmt::format("robot {}'s {} '{}' is also robot {}'s: every robot needs its own", b.robot, what,
                                     name, it->second));
    };
    once(namespaces, ns, "namespace", "namespace");
    once(topics, b.cmd_vel_topic, "cmd_vel.topic", "topic");
    once(topics, b.pose_topic, "pose.topic", "topic");
    if (b.pose_source == PoseSource::odom) once(frames, b.pose_frame, "pose.frame", "odometry frame");
    once(frames, b.base_frame, "base_frame", "base frame");
    out.robots.push_back(std::move(b));
  }
  return out;
}

std::vector<Remap> parse_ros_args(const std::vector<std::string>& args) {
  std::vector<Remap> rules;
  auto fail = [](const std::string& why) { throw InputError({"--ros-args", 0, ""}, why); };
  for (std::size_t a = 0; a < args.size(); ++a) {
    if (args[a] != "-r" && args[a] != "--remap")
      fail("'" + args[a] + "' is not supported: cotrack's node takes remapping rules only (-r FROM:=TO)");
    if (a + 1 >= args.size()) fail("-r needs a rule FROM:=TO");
    const std::string& rule = args[++a];
    const std::size_t at = rule.find(":=");
    if (at == std::string::npos) fail("'" + rule + "' is not a remapping rule FROM:=TO");
    Remap r{rule.substr(0, at), rule.substr(at + 2)};
    if (r.from.find(':') != std::string::npos)
      fail("'" + rule + "': a rule for one node only (node:FROM:=TO) is not supported; give FROM:=TO");
    if (r.from == "__ns") {
      if (const std::string why = ros_namespace_problem(r.to); !why.empty())
        fail("'" + rule + "': '" + r.to + "' is not a ROS 2 namespace: " + why);
      if (r.to.front() != '/') r.to.insert(0, "/");
    } else if (r.from.rfind("__", 0) == 0) {
      fail("'" + rule + "': only __ns is supported among ROS 2's special rules");
    } else {
      for (const std::string* n : {&r.from, &r.to})
        if (const std::string why = ros_topic_problem(*n); !why.empty())
          fail("'" + rule + "': '" + *n + "' is not a ROS 2 topic name: " + why);
    }
    rules.push_back(std::move(r));
  }
  return rules;
}

std::vector<std::string> apply_remaps(RosBindings& bindings, const std::vector<int>& robots,
                                      const std::vector<Remap>& rules) {
  std::vector<std::string> unmatched;
  for (const Remap& rule : rules)
    if (rule.from == "__ns" && robots.size() != 1)
      throw InputError({"--ros-args", 0, ""}, "__ns:= sets one node's namespace: host one robot (--robot I)");
  std::vector<bool> matched(rules.size(), false);
  for (int i : robots) {
    RosBinding& b = bindings.robots.at(static_cast<std::size_t>(i - 1));
    std::string ns = b.ros_namespace;
    for (std::size_t k = 0; k < rules.size(); ++k)
      if (rules[k].from == "__ns") ns = rules[k].to, matched[k] = true;
    b.cmd_vel_topic = resolve_ros_name(b.cmd_vel_name, ns, kNodeName);
    b.pose_topic = resolve_ros_name(b.pose_name, ns, kNodeName);
    // As rcl: a rule applies to a name when FROM resolves to it; the first rule that does wins.
    for (std::string* topic : {&b.cmd_vel_topic, &b.pose_topic})
      for (std::size_t k = 0; k < rules.size(); ++k)
        if (rules[k].from != "__ns" && resolve_ros_name(rules[k].from, ns, kNodeName) == *topic) {
          *topic = resolve_ros_name(rules[k].to, ns, kNodeName);
          matched[k] = true;
          break;
        }
  }
  for (std::size_t k = 0; k < rules.size(); ++k)
    if (!matched[k])
      unmatched.push_back("--ros-args: the rule " + rules[k].from + ":=" + rules[k].to +
                          " matches none of this node's base topics (cmd_vel, pose)");
  return unmatched;
}

Pose compose(const Pose& a, const Pose& b) noexcept {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, a.theta + b.theta};
}

Pose inverse(const Pose& p) noexcept {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  return {-(c * p.x + s * p.y), s * p.x - c * p.y, -p.theta};
}

Pose odom_origin_from(const Pose& scenario_pose, const Pose& first_odom) noexcept {
  Pose o = compose(scenario_pose, inverse(first_odom));
  o.theta = scenario_pose.theta - first_odom.theta;
  return o;
}

Pose odom_of(const Pose& origin, const Pose& world) noexcept {
  // origin⁻¹ ⊕ world, as the difference rotated back: exactly zero where the base booted.
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  const double dx = world.x - origin.x, dy = world.y - origin.y;
  return {c * dx + s * dy, -s * dx + c * dy, world.theta - origin.theta};
}

PoseWriter::PoseWriter(const Participant& participant, const RosBinding& b)
    : frame_(b.pose_frame), child_(b.base_frame) {
  if (b.pose_source == PoseSource::pose)
    pose_ = std::make_unique<Writer<wire::PoseStamped>>(participant, b.pose_dds(), QosProfile::publish_default());
  else
    odometry_ = std::make_unique<Writer<wire::Odometry>>(participant, b.pose_dds(), QosProfile::publish_default());
}
PoseWriter::~PoseWriter() = default;
PoseWriter::PoseWriter(PoseWriter&&) noexcept = default;
PoseWriter& PoseWriter::operator=(PoseWriter&&) noexcept = default;

void PoseWriter::write(const Pose& pose, const Velocity& u, const wire::Time& stamp) {
  if (odometry_) odometry_->write(odometry_of(pose, u, stamp, frame_, child_));
  else pose_->write(wire::PoseStamped{{stamp, frame_}, pose_msg_of(pose)});
}
std::uint32_t PoseWriter::matched_readers() const {
  return odometry_ ? odometry_->matched_readers() : pose_->matched_readers();
}
dds_entity_t PoseWriter::handle() const noexcept { return odometry_ ? odometry_->handle() : pose_->handle(); }

PoseInput::PoseInput(const RosBinding& binding, const Pose& scenario_pose)
    : binding_(binding), scenario_pose_(scenario_pose), origin_(binding.odom_origin) {}

PoseInput::Result PoseInput::take(std::string_view frame, const Pose& pose, double t_s) {
  if (frame != binding_.pose_frame) {
    ++wrong_frames_;
    return {Verdict::wrong_frame, {}};
  }
  if (binding_.pose_source != PoseSource::odom) return {Verdict::used, pose};
  if (!origin_) {
    if (!(t_s <= 0)) {
      ++without_origin_;
      return {Verdict::no_origin, {}};
    }
    origin_ = odom_origin_from(scenario_pose_, pose);
  }
  Pose w = compose(*origin_, pose);
  w.theta = wrap_angle(w.theta);
  return {Verdict::used, w};
}

OdomOriginListener::OdomOriginListener(const Participant& participant)
    // Transient-local and reliable, as tf2's static listener: each node's last message (all its
    // robots') is handed over on matching; deep enough for every node process's.
    : reader_(participant, TopicNames::tf_static(),
              QosProfile{QosProfile::Reliability::reliable, QosProfile::Durability::transient_local, 100}) {}

void OdomOriginListener::update(std::vector<PoseInput>& inputs) {
  for (const Received<wire::TFMessage>& m : reader_.take())
    for (const wire::TransformStamped& t : m.message.transforms) {
      const std::optional<double> yaw = yaw_from_quaternion(t.transform.rotation);
      if (t.header.frame_id != kWorldFrame || !yaw) continue;
      heard_.emplace_back(t.child_frame_id, Pose{t.transform.translation.x, t.transform.translation.y, *yaw});
    }
  for (PoseInput& in : inputs)
    if (!in.origin() && in.binding().pose_source == PoseSource::odom)
      for (const auto& [frame, origin] : heard_)
        if (frame == in.binding().pose_frame) in.set_origin(origin);
}

PoseReader::PoseReader(const Participant& participant, const RosBinding& b, int depth)
    : PoseReader(participant, b.pose_dds(), b.pose_source, depth) {}

PoseReader::PoseReader(const Participant& participant, const std::string& topic, PoseSource source, int depth)
    : PoseReader(participant, topic, source, QosProfile::subscribe_best_effort(depth)) {}

PoseReader::PoseReader(const Participant& participant, const std::string& topic, PoseSource source,
                       const QosProfile& qos) {
  if (source == PoseSource::pose)
    pose_ = std::make_unique<Reader<wire::PoseStamped>>(participant, topic, qos);
  else
    odometry_ = std::make_unique<Reader<wire::Odometry>>(participant, topic, qos);
}

PoseReader::~PoseReader() = default;
PoseReader::PoseReader(PoseReader&&) noexcept = default;
PoseReader& PoseReader::operator=(PoseReader&&) noexcept = default;

std::vector<HeardPose> PoseReader::take() {
  std::vector<HeardPose> out;
  if (odometry_) {
    for (const Received<wire::Odometry>& m : odometry_->take())
      if (const std::optional<PlanarOdometry> p = planar_of(m.message))
        out.push_back({m.message.header.frame_id, p->stamp_ns, {p->x, p->y, p->yaw}, p->velocity});
  } else {
    for (const Received<wire::PoseStamped>& m : pose_->take())
      if (const std::optional<double> yaw = yaw_from_quaternion(m.message.pose.orientation))
        out.push_back({m.message.header.frame_id, nanoseconds_of(m.message.header.stamp),
                       {m.message.pose.position.x, m.message.pose.position.y, *yaw}, std::nullopt});
  }
  return out;
}

bool PoseReader::wait(std::chrono::nanoseconds timeout) {
  return odometry_ ? odometry_->wait(timeout) : pose_->wait(timeout);
}
std::uint32_t PoseReader::matched_writers() const {
  return odometry_ ? odometry_->matched_writers() : pose_->matched_writers();
}
dds_entity_t PoseReader::handle() const noexcept { return odometry_ ? odometry_->handle() : pose_->handle(); }
void PoseReader::attach_matched_to(WaitSet& waitset) const {
  if (odometry_) waitset.attach_matched(*odometry_);
  else waitset.attach_matched(*pose_);
}

void PoseReader::attach_data_to(WaitSet& waitset) const {
  if (odometry_) waitset.attach(*odometry_);
  else waitset.attach(*pose_);
}
std::uint64_t PoseReader::rejected() const noexcept { return odometry_ ? odometry_->rejected() : pose_->rejected(); }

std::pair<std::optional<int>, Pose> parse_odom_origin(std::string_view text) {
  auto fail = [&] {
    throw InputError({"--odom-origin", 0, ""},
                     "expected x,y,theta or I=x,y,theta (metres, radians), got '" + std::string(text) + "'");
  };
  std::optional<int> robot;
  std::string rest(text);
  if (const std::size_t eq = rest.find('='); eq != std::string::npos) {
    char* end = nullptr;
    const long id = std::strtol(rest.c_str(), &end, 10);
    if (end != rest.c_str() + eq || id < 1) fail();
    robot = static_cast<int>(id);
    rest.erase(0, eq + 1);
  }
  double v[3];
  const char* p = rest.c_str();
  for (int k = 0; k < 3; ++k) {
    char* end = nullptr;
    errno = 0;
    v[k] = std::strtod(p, &end);
    if (end == p || errno != 0 || !std::isfinite(v[k])) fail();
    p = end;
    if (k < 2) {
      if (*p != ',') fail();
      ++p;
    }
  }
  if (*p != '\0') fail();
  return {robot, Pose{v[0], v[1], v[2]}};
}

std::string odom_origin_text(int robot, const Pose& o) {
  return fmt::format("{}={:.17g},{:.17g},{:.17g}", robot, o.x, o.y, o.theta);
}

}  // namespace cotrack::runtime
