#pragma once
// RAII wrappers for Fast DDS entities, created from the project's QoS XML profile
// (config/qos/lfc_qos.xml). One Participant per process; Writer<T>/Reader<T> per topic.
//
// Errors: construction throws DdsError naming the entity, the topic, the profile and why (start-up
// only). At run time, write() and take() return false/status codes; QoS incompatibilities are
// counted by listeners (Fast DDS threads) and readable through atomics, and are reported by
// name (qos_policy_name()).
//
// Copy/move: none of these is copyable or movable (they own DDS entities whose listeners point
// back at them). Destruction deletes the entity; the Participant must outlive its readers/writers.
//
// RT-safety is per method below. Creation and destruction are never RT-safe.

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "lfc/dds/sample_tap.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <map>
#include <string>
#include <vector>

namespace lfc::dds {

namespace fdds = eprosima::fastdds::dds;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The three QoS classes of config/qos/lfc_qos.xml.
enum class QosClass : std::uint8_t {
  Stream,   // best effort, volatile, keep last 1: poses, odom, reference, setpoint, obstacles
  State,    // reliable, transient local, keep last 1: flight mode, health
  Command,  // reliable, keep last 16 (writer transient local, reader volatile): commands and acks
};
inline constexpr const char* kParticipantProfile = "lfc_participant";
[[nodiscard]] const char* writer_profile(QosClass c) noexcept;  // "lfc_stream_writer", ...
[[nodiscard]] const char* reader_profile(QosClass c) noexcept;  // "lfc_stream_reader", ...
[[nodiscard]] const char* to_string(QosClass c) noexcept;       // "stream", "state", "command"
/// "RELIABILITY", "DURABILITY", ... for a Fast DDS QosPolicyId_t. RT-safe.
[[nodiscard]] const char* qos_policy_name(std::uint32_t policy_id) noexcept;

/// Loads the XML profile file into the process's Fast DDS factory (idempotent per path).
/// Throws DdsError naming the file when it is missing or does not parse.
void load_qos_profiles(const std::string& xml_path);

class WriterBase;

/// The process's DomainParticipant, from profile lfc_participant on `domain_id`.
class Participant {
 public:
  /// `listener` (optional, not owned) receives discovery callbacks (lfc-topic list).
  /// `enclave_dir` (optional): a DDS Security enclave (lfc/dds/security.hpp), checked first;
  /// a refused one throws SecurityError naming the file and the reason, never a fallback to an
  /// unauthenticated participant. With an enclave, readers and writers get no data sharing
  /// (Fast DDS refuses it with security).
  Participant(int domain_id, const std::string& qos_file,
              fdds::DomainParticipantListener* listener = nullptr, const std::string& enclave_dir = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  Participant(Participant&&) = delete;
  Participant& operator=(Participant&&) = delete;

  /// The topic `name` with `type` (registered on first use; `type` is owned from here on, and
  /// discarded when the name is already registered). Throws DdsError when `name` already exists
  /// with another type. Not RT-safe.
  fdds::Topic* topic(const std::string& name, fdds::TopicDataType* type);
  [[nodiscard]] fdds::DomainParticipant* get() const noexcept { return participant_; }
  [[nodiscard]] fdds::Publisher* publisher() const noexcept { return publisher_; }
  [[nodiscard]] fdds::Subscriber* subscriber() const noexcept { return subscriber_; }
  [[nodiscard]] int domain_id() const noexcept { return domain_id_; }
  [[nodiscard]] bool secure() const noexcept { return !enclave_subject_.empty(); }
  /// For start-up log lines: "DDS unauthenticated" or "DDS Security: enclave DIR (CN=..,O=..)".
  [[nodiscard]] std::string security_summary() const;
  /// The DataReaderQos / DataWriterQos of a profile. Throws DdsError naming it when missing.
  [[nodiscard]] fdds::DataReaderQos reader_qos(QosClass c) const;
  [[nodiscard]] fdds::DataWriterQos writer_qos(QosClass c) const;
  /// The tap that endpoints created from now on offer themselves to (not owned; must outlive
  /// them). Set at start-up, before the endpoints. Not RT-safe.
  void set_tap(SampleTap* tap) noexcept { tap_ = tap; }
  [[nodiscard]] SampleTap* tap() const noexcept { return tap_; }
  /// Samples published so far by each writer alive on this participant, by topic name (the
  /// daemon's own published counters). Not RT-safe.
  [[nodiscard]] std::map<std::string, std::uint64_t> published_counts() const;

 private:
  friend class WriterBase;
  SampleTap* tap_ = nullptr;
  std::vector<const WriterBase*> writers_;  // guarded by mutex_
  int domain_id_;
  std::string enclave_dir_;
  std::string enclave_subject_;  // "" = no security
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  mutable std::mutex mutex_;
};

/// Match and QoS-incompatibility bookkeeping shared by readers and writers (Fast DDS threads
/// write, any thread reads).
struct MatchStatus {
  std::atomic<int> matched{0};
  std::atomic<std::uint32_t> incompatible_count{0};
  std::atomic<std::uint32_t> last_incompatible_policy{0};
};

/// An untyped DataWriter: topic, QoS and listener. Typed use goes through Writer<T>.
class WriterBase : private fdds::DataWriterListener {
 public:
  WriterBase(Participant& p, const std::string& topic, fdds::TopicDataType* type, QosClass qos);
  ~WriterBase() override;
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;
  WriterBase(WriterBase&&) = delete;
  WriterBase& operator=(WriterBase&&) = delete;

  /// Publishes a sample of this writer's type (and hands it to the participant's tap when it
  /// was published). Not RT-safe (Fast DDS locks and may allocate).
  bool write_untyped(void* sample) noexcept;
  /// Samples published (write accepted by Fast DDS) since construction. Any thread.
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }
  /// Waits up to timeout_ms for at least `count` matched readers. Not RT-safe.
  bool wait_for_readers(int count, int timeout_ms) const noexcept;
  [[nodiscard]] const MatchStatus& status() const noexcept { return status_; }
  [[nodiscard]] const std::string& topic_name() const noexcept { return topic_name_; }
  [[nodiscard]] fdds::DataWriter* get() const noexcept { return writer_; }

 private:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override;
  void on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) override;

  Participant& participant_;
  std::string topic_name_;
  fdds::DataWriter* writer_ = nullptr;
  MatchStatus status_;
  std::atomic<std::uint64_t> published_{0};
  SampleTap* tap_ = nullptr;
  int tap_id_ = -1;
};

/// An untyped DataReader. `qos` picks the profile; `override_qos` (optional) replaces it
/// (lfc-topic adapts to what a discovered writer offers).
class ReaderBase : private fdds::DataReaderListener {
 public:
  ReaderBase(Participant& p, const std::string& topic, fdds::TopicDataType* type, QosClass qos,
             const fdds::DataReaderQos* override_qos = nullptr);
  ~ReaderBase() override;
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;
  ReaderBase(ReaderBase&&) = delete;
  ReaderBase& operator=(ReaderBase&&) = delete;

  /// Takes the next sample into caller-owned `sample`. RT-safety: no allocation for types
  /// without unbounded members (see docs/dds.md "Memory on the take path"); takes a Fast DDS
  /// internal mutex briefly.
  bool take_untyped(void* sample, fdds::SampleInfo& info) noexcept;
  [[nodiscard]] const MatchStatus& status() const noexcept { return status_; }
  [[nodiscard]] const std::string& topic_name() const noexcept { return topic_name_; }
  [[nodiscard]] fdds::DataReader* get() const noexcept { return reader_; }

 private:
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override;
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override;

  Participant& participant_;
  std::string topic_name_;
  fdds::DataReader* reader_ = nullptr;
  MatchStatus status_;
  SampleTap* tap_ = nullptr;
  int tap_id_ = -1;
};

/// A typed writer: `PubSubT` is a fastddsgen PubSubType (geometry_msgs::msg::PoseStampedPubSubType).
template <class PubSubT>
class Writer : public WriterBase {
 public:
  using Msg = typename PubSubT::type;
  Writer(Participant& p, const std::string& topic, QosClass qos) : WriterBase(p, topic, new PubSubT(), qos) {}
  /// Not RT-safe (see write_untyped). Returns false when Fast DDS refused the sample.
  bool write(const Msg& m) noexcept { return write_untyped(const_cast<Msg*>(&m)); }
};

/// A typed reader.
template <class PubSubT>
class Reader : public ReaderBase {
 public:
  using Msg = typename PubSubT::type;
  Reader(Participant& p, const std::string& topic, QosClass qos,
         const fdds::DataReaderQos* override_qos = nullptr)
      : ReaderBase(p, topic, new PubSubT(), qos, override_qos) {}
  /// True when a valid sample was taken into `m` (see take_untyped for RT-safety).
  bool take(Msg& m, fdds::SampleInfo& info) noexcept { return take_untyped(&m, info); }
};

}  // namespace lfc::dds
