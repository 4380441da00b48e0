#include "cotrack/runtime/mcap_recorder.hpp"

#include <exception>
#include <optional>
#include <stdexcept>

#include "cotrack/runtime/cdr.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/fleet_topics.hpp"
#include "cotrack/runtime/ros2_mcap.hpp"

namespace cotrack::runtime {

struct McapRecorder::State {
  State(const Participant& participant, const std::vector<int>& robot_ids, const FleetTopicOptions& topics,
        std::filesystem::path file, bool chunked, std::string key)
      : readers(participant, robot_ids, topics), mcap(std::move(file), chunked, std::move(key)),
        channels(readers.topics().size(), 0) {}
  FleetTopicReaders readers;
  Ros2McapWriter mcap;
  std::vector<std::uint16_t> channels;  // per topic; 0 until its first sample
  bool sim_time = false;
  std::int64_t clock_ns = 0;  // the newest rt/clock taken
  std::exception_ptr error;
};

McapRecorder::McapRecorder(std::uint32_t domain_id, const std::vector<int>& robot_ids, std::filesystem::path file,
                           McapRecorderOptions options, std::string key)
    : participant_(domain_id, RosDistro::jazzy, options.security) {
  FleetTopicOptions topics{options.robot_prefix, options.cmd_vel, options.sim_time, options.sim_time, true, true, std::nullopt};
  topics.bindings = options.bindings;
  state_ = std::make_unique<State>(participant_, robot_ids, topics, std::move(file), options.chunked, std::move(key));
  state_->sim_time = options.sim_time;
  thread_ = std::thread([this] { run(); });
}

McapRecorder::~McapRecorder() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  // Not closed: the McapWriter removes its temporary.
}

std::size_t McapRecorder::robot_odometry_matched() const { return state_->readers.robot_odometry_matched(); }

void McapRecorder::take_all() {
  std::vector<std::size_t> all(state_->readers.topics().size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  take(all);
}

void McapRecorder::take(const std::vector<std::size_t>& which) {
  State& st = *state_;
  st.readers.take(which, [&](std::size_t ti, std::span<const std::uint8_t> bytes, std::int64_t source_ns, std::int64_t taken_ns,
                         std::uint64_t) {
    const FleetTopic& t = st.readers.topics()[ti];
    if (t.kind == FleetTopicKind::clock)
      if (const wire::Decoded<wire::Clock> c = wire::decode<wire::Clock>(bytes.data(), bytes.size()); c.message)
        st.clock_ns = std::max(st.clock_ns, nanoseconds_of(c.message->clock));
    if (st.channels[ti] == 0) st.channels[ti] = st.mcap.add_topic(t.dds_topic, t.ros_type, t.offered);
    st.mcap.write(st.channels[ti], st.sim_time ? st.clock_ns : taken_ns, source_ns, bytes);
    ++messages_;
  });
}

void McapRecorder::run() {
  try {
    // Woken by a sample (or every 50 ms): only the topics the wait names hold samples.
    while (!stop_) take(state_->readers.wait(DDS_MSECS(50)));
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
