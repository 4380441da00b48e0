#include "cotrack/runtime/dds.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsrt/log.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>

#include "cotrack/error.hpp"
#include "cotrack/runtime/cdr.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "serialized_take.hpp"
#include "type_support.hpp"

namespace cotrack::runtime {
namespace {

std::string reason(dds_return_t code) { return dds_strretcode(code); }

/// Cyclone's log lines while a participant starts, kept instead of printed.
class LogCapture {
 public:
  LogCapture() { dds_set_log_sink(&LogCapture::sink, this); }
  ~LogCapture() { dds_set_log_sink(nullptr, nullptr); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  /// The captured lines, joined by "; ", without their headers and line ends.
  std::string text() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return text_;
  }

 private:
  static void sink(void* self, const dds_log_data_t* data) {
    auto* c = static_cast<LogCapture*>(self);
    std::string line(data->message, data->size);
    while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
    if (line.empty()) return;
    std::lock_guard<std::mutex> lock(c->mutex_);
    if (c->text_.size() > 400) return;
    if (!c->text_.empty()) c->text_ += "; ";
    c->text_ += line;
  }
  mutable std::mutex mutex_;
  std::string text_;
};

/// A QoS object for one profile.
class Qos {
 public:
  explicit Qos(const QosProfile& p) : qos_(dds_create_qos()) {
    dds_qset_reliability(qos_,
                         p.reliability == QosProfile::Reliability::reliable ? DDS_RELIABILITY_RELIABLE
                                                                           : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_durability(qos_, p.durability == QosProfile::Durability::transient_local
                                  ? DDS_DURABILITY_TRANSIENT_LOCAL
                                  : DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, p.depth);
  }
  ~Qos() { dds_delete_qos(qos_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  const dds_qos_t* get() const noexcept { return qos_; }

 private:
  dds_qos_t* qos_;
};

dds_entity_t checked(dds_entity_t e, const std::string& what) {
  if (e < 0) throw DdsError(what, e);
  return e;
}

// dds_waitset_wait refuses a negative relative timeout (DDS_RETCODE_BAD_PARAMETER). A caller
// that computes "deadline − now" can get one whenever it is preempted between its check and
// its wait, so a deadline already past is a poll here, not an error: the plant died of exactly
// that once on a loaded machine, and the sim clock stopped with it.
dds_duration_t relative_timeout(std::chrono::nanoseconds timeout) noexcept {
  return std::max<dds_duration_t>(timeout.count(), 0);
}

dds_entity_t endpoint(dds_entity_t e, const Participant& p, const char* what, const std::string& topic) {
  refuse_if_not_allowed(e, p, what, topic);
  return e;
}

template <class M>
Entity make_topic(const Participant& p, const std::string& name) {
  return Entity(checked(endpoint(dds_create_topic(p.handle(), detail::TypeSupport<M>::descriptor(), name.c_str(),
                                                  nullptr, nullptr),
                                 p, "publish or subscribe", name),
                        "cannot create DDS topic " + name));
}

}  // namespace

DdsError::DdsError(const std::string& what, dds_return_t code)
    : std::runtime_error(what + ": " + reason(code)), code_(code) {}

void refuse_if_not_allowed(dds_return_t rc, const Participant& p, const char* what, const std::string& topic) {
  if (rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY && p.secured())
    throw InputError({p.permissions_file(), 0, ""}, "enclave " + p.enclave() + " may not " + what + " " + topic +
                                                        " (Not Allowed By Security)");
}

std::string Participant::permissions_file() const {
  return security_.secure_root.empty() ? std::string("permissions.p7s") : security_.secure_root + "/permissions.p7s";
}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

Participant::Participant(std::uint32_t domain_id, RosDistro distro, ParticipantSecurity security)
    : domain_id_(domain_id), distro_(distro), security_(std::move(security)) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  dds_entity_t e;
  std::string log;
  {
    // rmw_cyclonedds: USER_DATA "enclave=<enclave>;" (rmw_node.cpp, rmw_create_node's participant).
    const std::string user_data = "enclave=" + security_.enclave + ";";
    dds_qos_t* qos = dds_create_qos();
    dds_qset_userdata(qos, user_data.data(), user_data.size());
    for (const auto& [name, value] : security_.properties) dds_qset_prop(qos, name.c_str(), value.c_str());
    LogCapture capture;
    e = dds_create_participant(domain_id, qos, nullptr);
    log = capture.text();
    dds_delete_qos(qos);
  }
  if (e < 0 && security_.secured()) {
    // Its files were all there (security/environment.cpp checks): DDS Security refused them.
    throw InputError({security_.secure_root, 0, ""},
                     "DDS Security refused enclave " + security_.enclave + " on domain " + std::to_string(domain_id) +
                         ": " + (log.empty() ? reason(e) : log));
  }
  if (e < 0) {
    // Cyclone's own words when it logged any (they name the setting), else its return code.
    const std::string message = "DDS cannot start on domain " + std::to_string(domain_id) + ": " +
                                (log.empty() ? reason(e) : log);
    throw InputError({uri && *uri ? "CYCLONEDDS_URI" : "DDS", 0, ""}, message);
  }
  entity_ = Entity(e);
}

template <class M>
Writer<M>::Writer(const Participant& participant, const std::string& topic, const QosProfile& qos)
    : topic_name_(topic), topic_(make_topic<M>(participant, topic)) {
  const Qos q(qos);
  writer_ = Entity(checked(endpoint(dds_create_writer(participant.handle(), topic_.get(), q.get(), nullptr),
                                    participant, "publish", topic),
                           "cannot create a DDS writer on " + topic));
}

template <class M>
void Writer<M>::write(const M& m) {
  const typename detail::TypeSupport<M>::C c = detail::to_c(m);
  const dds_return_t rc = dds_write(writer_.get(), &c);
  if (rc < 0) throw DdsError("cannot write on " + topic_name_, rc);
}

template <class M>
bool Writer<M>::wait_for_acks(std::chrono::nanoseconds timeout) const {
  return dds_wait_for_acks(writer_.get(), std::max<std::int64_t>(0, timeout.count())) == DDS_RETCODE_OK;
}

template <class M>
std::uint32_t Writer<M>::matched_readers() const {
  dds_publication_matched_status_t s{};
  if (dds_get_publication_matched_status(writer_.get(), &s) < 0) return 0;
  return s.current_count;
}

template <class M>
Reader<M>::Reader(const Participant& participant, const std::string& topic, const QosProfile& qos)
    : topic_name_(topic), topic_(make_topic<M>(participant, topic)) {
  const Qos q(qos);
  reader_ = Entity(checked(endpoint(dds_create_reader(participant.handle(), topic_.get(), q.get(), nullptr),
                                    participant, "subscribe", topic),
                           "cannot create a DDS reader on " + topic));
  condition_ = Entity(checked(dds_create_readcondition(reader_.get(), DDS_ANY_STATE),
                              "cannot create a read condition on " + topic));
  waitset_ = Entity(checked(dds_create_waitset(participant.handle()), "cannot create a DDS waitset"));
  checked(dds_waitset_attach(waitset_.get(), condition_.get(), 0), "cannot attach to a DDS waitset");
}

template <class M>
std::vector<Received<M>> Reader<M>::take() {
  // The serialized samples, decoded by wire::decode (cdr.hpp, fuzzed by tests/fuzz), not by
  // Cyclone's dds_take: Cyclone 0.10.2 accepts an XCDR2-encapsulated sample of a final type
  // on receipt, and its deserializer then reads past an Odometry whose normalized body is
  // short (288 bytes beyond the sample). decode refuses anything but XCDR1.
  std::vector<Received<M>> out;
  for (;;) {
    const std::int64_t now = system_now_ns();
    const dds_return_t n =
        detail::take_serialized_batch(reader_.get(), [&](const unsigned char* data, std::size_t size, const dds_sample_info_t& info) {
          wire::Decoded<M> d = wire::decode<M>(data, size);
          if (!d.message) {
            ++rejected_;
            return;
          }
          ++accepted_;
          out.push_back({std::move(*d.message), info.source_timestamp, now, info.publication_handle});
        });
    if (n < 0) throw DdsError("cannot take from " + topic_name_, n);
    if (n < detail::kSerializedBatch) break;
  }
  return out;
}

template <class M>
bool Reader<M>::wait(std::chrono::nanoseconds timeout) {
  const dds_return_t n = dds_waitset_wait(waitset_.get(), nullptr, 0, relative_timeout(timeout));
  if (n < 0) throw DdsError("cannot wait on " + topic_name_, n);
  return n > 0;
}

template <class M>
std::uint32_t Reader<M>::matched_writers() const {
  dds_subscription_matched_status_t s{};
  if (dds_get_subscription_matched_status(reader_.get(), &s) < 0) return 0;
  return s.current_count;
}

namespace detail {

dds_return_t take_serialized_batch(
    dds_entity_t reader, const std::function<void(const unsigned char*, std::size_t, const dds_sample_info_t&)>& each) {
  ddsi_serdata* samples[kSerializedBatch] = {nullptr};
  dds_sample_info_t infos[kSerializedBatch];
  const dds_return_t n = dds_takecdr(reader, samples, kSerializedBatch, infos, DDS_ANY_STATE);
  std::vector<unsigned char> bytes;
  for (dds_return_t i = 0; i < n; ++i) {
    if (infos[i].valid_data) {
      bytes.resize(ddsi_serdata_size(samples[i]));
      ddsi_serdata_to_ser(samples[i], 0, bytes.size(), bytes.data());
    }
    ddsi_serdata_unref(samples[i]);
    if (infos[i].valid_data) each(bytes.data(), bytes.size(), infos[i]);
  }
  return n;
}

}  // namespace detail

WaitSet::WaitSet(const Participant& participant)
    : waitset_(checked(dds_create_waitset(participant.handle()), "cannot create a DDS waitset")) {}

void WaitSet::attach_condition(dds_entity_t condition) {
  checked(dds_waitset_attach(waitset_.get(), condition, 0), "cannot attach to a DDS waitset");
}

void WaitSet::attach_matched_status(dds_entity_t reader) {
  checked(dds_set_status_mask(reader, DDS_SUBSCRIPTION_MATCHED_STATUS), "cannot watch a DDS reader's matches");
  checked(dds_waitset_attach(waitset_.get(), reader, 0), "cannot attach to a DDS waitset");
}

bool WaitSet::wait(std::chrono::nanoseconds timeout) {
  const dds_return_t n = dds_waitset_wait(waitset_.get(), nullptr, 0, relative_timeout(timeout));
  if (n < 0) throw DdsError("cannot wait on a DDS waitset", n);
  return n > 0;
}

#define COTRACK_RUNTIME_INSTANTIATE(M) \
  template class Writer<M>;            \
  template class Reader<M>;
COTRACK_RUNTIME_INSTANTIATE(wire::Header)
COTRACK_RUNTIME_INSTANTIATE(wire::Twist)
COTRACK_RUNTIME_INSTANTIATE(wire::TwistStamped)
COTRACK_RUNTIME_INSTANTIATE(wire::Odometry)
COTRACK_RUNTIME_INSTANTIATE(wire::PoseStamped)
COTRACK_RUNTIME_INSTANTIATE(wire::Clock)
COTRACK_RUNTIME_INSTANTIATE(wire::Broadcast)
COTRACK_RUNTIME_INSTANTIATE(wire::Ready)
COTRACK_RUNTIME_INSTANTIATE(wire::Origin)
#undef COTRACK_RUNTIME_INSTANTIATE
template class Reader<wire::TFMessage>;  // read only (TfWriter writes it: runtime/tf.hpp)

}  // namespace cotrack::runtime
