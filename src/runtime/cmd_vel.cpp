#include "cotrack/runtime/cmd_vel.hpp"

#include "cotrack/error.hpp"
#include "cotrack/runtime/conversions.hpp"

namespace cotrack::runtime {

CmdVelType parse_cmd_vel_type(std::string_view text) {
  if (text == "twist") return CmdVelType::twist;
  if (text == "twist-stamped") return CmdVelType::twist_stamped;
  throw InputError({"--cmd-vel", 0, ""}, "expected twist or twist-stamped, got '" + std::string(text) + "'");
}

const char* cmd_vel_type_name(CmdVelType t) noexcept { return t == CmdVelType::twist ? "twist" : "twist-stamped"; }

CmdVelWriter::CmdVelWriter(const Participant& p, const std::string& topic, CmdVelType type, std::string frame_id)
    : type_(type), frame_id_(std::move(frame_id)) {
  if (type == CmdVelType::twist)
    twist_ = std::make_unique<Writer<wire::Twist>>(p, topic, QosProfile::publish_default());
  else
    stamped_ = std::make_unique<Writer<wire::TwistStamped>>(p, topic, QosProfile::publish_default());
}

void CmdVelWriter::write(const Velocity& u, const wire::Time& stamp) {
  if (twist_)
    twist_->write(twist_of(u));
  else
    stamped_->write(wire::TwistStamped{{stamp, frame_id_}, twist_of(u)});
}

std::uint32_t CmdVelWriter::matched_readers() const {
  return twist_ ? twist_->matched_readers() : stamped_->matched_readers();
}

CmdVelReader::CmdVelReader(const Participant& p, const std::string& topic, CmdVelType type) {
  if (type == CmdVelType::twist)
    twist_ = std::make_unique<Reader<wire::Twist>>(p, topic, QosProfile::subscribe_best_effort());
  else
    stamped_ = std::make_unique<Reader<wire::TwistStamped>>(p, topic, QosProfile::subscribe_best_effort());
}

std::vector<CmdVelReader::Command> CmdVelReader::take() {
  std::vector<Command> out;
  if (twist_) {
    for (const auto& r : twist_->take()) out.push_back({velocity_of(r.message), std::nullopt, r.taken_at_ns, r.publication_handle});
  } else {
    for (const auto& r : stamped_->take())
      out.push_back({velocity_of(r.message.twist), nanoseconds_of(r.message.header.stamp), r.taken_at_ns,
                     r.publication_handle});
  }
  return out;
}

void CmdVelReader::attach_to(WaitSet& waitset) const {
  if (twist_)
    waitset.attach(*twist_);
  else
    waitset.attach(*stamped_);
}

std::uint64_t CmdVelReader::accepted() const noexcept { return twist_ ? twist_->accepted() : stamped_->accepted(); }
std::uint64_t CmdVelReader::rejected() const noexcept { return twist_ ? twist_->rejected() : stamped_->rejected(); }

}  // namespace cotrack::runtime
