#include "lfc/dds/entities.hpp"

#include "lfc/dds/security.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <filesystem>
#include <set>
#include <thread>

namespace lfc::dds {
namespace {
using RC = eprosima::fastrtps::types::ReturnCode_t;
}  // namespace

const char* writer_profile(QosClass c) noexcept {
  switch (c) {
    case QosClass::Stream: return "lfc_stream_writer";
    case QosClass::State: return "lfc_state_writer";
    case QosClass::Command: return "lfc_command_writer";
  }
  return "lfc_stream_writer";
}

const char* reader_profile(QosClass c) noexcept {
  switch (c) {
    case QosClass::Stream: return "lfc_stream_reader";
    case QosClass::State: return "lfc_state_reader";
    case QosClass::Command: return "lfc_command_reader";
  }
  return "lfc_stream_reader";
}

const char* to_string(QosClass c) noexcept {
  switch (c) {
    case QosClass::Stream: return "stream";
    case QosClass::State: return "state";
    case QosClass::Command: return "command";
  }
  return "stream";
}

const char* qos_policy_name(std::uint32_t id) noexcept {
  static constexpr const char* kNames[] = {
      "INVALID", "USER_DATA", "DURABILITY", "PRESENTATION", "DEADLINE", "LATENCY_BUDGET",
      "OWNERSHIP", "OWNERSHIP_STRENGTH", "LIVELINESS", "TIME_BASED_FILTER", "PARTITION",
      "RELIABILITY", "DESTINATION_ORDER", "HISTORY", "RESOURCE_LIMITS", "ENTITY_FACTORY",
      "WRITER_DATA_LIFECYCLE", "READER_DATA_LIFECYCLE", "TOPIC_DATA", "GROUP_DATA",
      "TRANSPORT_PRIORITY", "LIFESPAN", "DURABILITY_SERVICE", "DATA_REPRESENTATION",
      "TYPE_CONSISTENCY_ENFORCEMENT"};
  return id < std::size(kNames) ? kNames[id] : "FASTDDS_EXTENSION";
}

void load_qos_profiles(const std::string& xml_path) {
  static std::mutex m;
  static std::set<std::string> loaded;
  const std::lock_guard<std::mutex> lock(m);
  if (loaded.count(xml_path) != 0) return;
  if (!std::filesystem::exists(xml_path)) throw DdsError("QoS profile file " + xml_path + ": no such file");
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(xml_path) != RC::RETCODE_OK) {
    throw DdsError("QoS profile file " + xml_path + ": Fast DDS could not parse it (see its log above)");
  }
  loaded.insert(xml_path);
}

Participant::Participant(int domain_id, const std::string& qos_file, fdds::DomainParticipantListener* listener,
                         const std::string& enclave_dir)
    : domain_id_(domain_id) {
  if (domain_id < 0 || domain_id > 232) throw DdsError("DDS domain id " + std::to_string(domain_id) + " is outside [0, 232]");
  load_qos_profiles(qos_file);
  auto* f = fdds::DomainParticipantFactory::get_instance();
  // Data-available statuses stay with the readers' StatusConditions (WaitSets), never listeners.
  fdds::StatusMask mask = fdds::StatusMask::all();
  mask >> fdds::StatusMask::data_available() >> fdds::StatusMask::data_on_readers();
  if (!listener) mask = fdds::StatusMask::none();
  if (enclave_dir.empty()) {
    participant_ = f->create_participant_with_profile(static_cast<fdds::DomainId_t>(domain_id), kParticipantProfile,
                                                      listener, mask);
  } else {
    const Enclave enclave = load_enclave(enclave_dir);
    fdds::DomainParticipantQos qos;
    if (f->get_participant_qos_from_profile(kParticipantProfile, qos) != RC::RETCODE_OK) {
      throw DdsError(std::string("participant profile ") + kParticipantProfile + " is missing from " + qos_file);
    }
    add_security_properties(enclave, qos);
    participant_ = f->create_participant(static_cast<fdds::DomainId_t>(domain_id), qos, listener, mask);
    if (!participant_) {
      // The files passed load_enclave(); what Fast DDS refused is in its own log above.
      throw SecurityError("DDS participant on domain " + std::to_string(domain_id) + " with enclave " + enclave.dir +
                          " could not be created: Fast DDS's security plugins refused it (see their log above; "
                          "governance or permissions from another keystore?)");
    }
    enclave_dir_ = enclave.dir;
    enclave_subject_ = enclave.subject;
  }
  if (!participant_) {
    throw DdsError("DDS participant on domain " + std::to_string(domain_id) + " from profile " +
                   kParticipantProfile + " in " + qos_file + " could not be created");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    f->delete_participant(participant_);
    throw DdsError("DDS publisher/subscriber on domain " + std::to_string(domain_id) + " could not be created");
  }
}

std::string Participant::security_summary() const {
  if (!secure()) return "DDS unauthenticated";
  return "DDS Security: enclave " + enclave_dir_ + " (" + enclave_subject_ + ")";
}

Participant::~Participant() {
  // Stop discovery callbacks before the listener owner goes away.
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic(const std::string& name, fdds::TopicDataType* type) {
  fdds::TypeSupport ts(type);
  const std::string type_name = ts.get_type_name();
  const std::lock_guard<std::mutex> lock(mutex_);
  if (fdds::TopicDescription* d = participant_->lookup_topicdescription(name)) {
    if (d->get_type_name() != type_name) {
      throw DdsError("topic " + name + " is already used with type " + d->get_type_name() + ", not " + type_name);
    }
    return static_cast<fdds::Topic*>(d);
  }
  if (participant_->find_type(type_name).empty() && ts.register_type(participant_) != RC::RETCODE_OK) {
    throw DdsError("type " + type_name + " could not be registered on domain " + std::to_string(domain_id_));
  }
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("topic " + name + " (" + type_name + ") could not be created");
  return t;
}

fdds::DataReaderQos Participant::reader_qos(QosClass c) const {
  fdds::DataReaderQos q;
  if (subscriber_->get_datareader_qos_from_profile(reader_profile(c), q) != RC::RETCODE_OK) {
    throw DdsError(std::string("QoS profile ") + reader_profile(c) + " is missing from the XML profile file");
  }
  return q;
}

fdds::DataWriterQos Participant::writer_qos(QosClass c) const {
  fdds::DataWriterQos q;
  if (publisher_->get_datawriter_qos_from_profile(writer_profile(c), q) != RC::RETCODE_OK) {
    throw DdsError(std::string("QoS profile ") + writer_profile(c) + " is missing from the XML profile file");
  }
  return q;
}

// ---------------------------------------------------------------------------------------------

namespace {
SampleTap::EndpointQos endpoint_qos(const fdds::ReliabilityQosPolicy& r, const fdds::DurabilityQosPolicy& d,
                                    const fdds::HistoryQosPolicy& h) {
  SampleTap::EndpointQos e;
  e.reliable = r.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = d.kind != fdds::VOLATILE_DURABILITY_QOS;
  e.keep_last_depth = h.kind == fdds::KEEP_LAST_HISTORY_QOS ? static_cast<std::uint32_t>(h.depth) : 0;
  return e;
}
}  // namespace

WriterBase::WriterBase(Participant& p, const std::string& topic, fdds::TopicDataType* type, QosClass qos)
    : participant_(p), topic_name_(topic) {
  const std::string type_name = type->getName();  // p.topic() may discard `type`
  fdds::Topic* t = p.topic(topic, type);
  fdds::StatusMask mask = fdds::StatusMask::publication_matched();
  mask << fdds::StatusMask::offered_incompatible_qos();
  fdds::DataWriterQos q = p.writer_qos(qos);
  if (p.secure()) q.data_sharing().off();  // "Data sharing cannot be used with security protection"
  writer_ = p.publisher()->create_datawriter(t, q, this, mask);
  if (!writer_) {
    throw DdsError("DDS writer for " + topic + " with profile " + writer_profile(qos) + " could not be created");
  }
  if (p.tap() != nullptr) {
    tap_id_ = p.tap()->attach(topic, type_name, true, endpoint_qos(q.reliability(), q.durability(), q.history()));
    if (tap_id_ >= 0) tap_ = p.tap();
  }
  const std::lock_guard<std::mutex> lock(p.mutex_);
  p.writers_.push_back(this);
}

WriterBase::~WriterBase() {
  {
    const std::lock_guard<std::mutex> lock(participant_.mutex_);
    std::erase(participant_.writers_, this);
  }
  writer_->set_listener(nullptr);
  participant_.publisher()->delete_datawriter(writer_);
}

bool WriterBase::write_untyped(void* sample) noexcept {
  if (!writer_->write(sample)) return false;
  published_.fetch_add(1, std::memory_order_relaxed);
  if (tap_ != nullptr) tap_->on_sample(tap_id_, sample);
  return true;
}

std::map<std::string, std::uint64_t> Participant::published_counts() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::uint64_t> out;
  for (const WriterBase* w : writers_) out[w->topic_name()] += w->published();
  return out;
}

bool WriterBase::wait_for_readers(int count, int timeout_ms) const noexcept {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (status_.matched.load() < count) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

void WriterBase::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) {
  status_.matched.store(s.current_count);
}

void WriterBase::on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) {
  status_.incompatible_count.store(s.total_count);
  status_.last_incompatible_policy.store(static_cast<std::uint32_t>(s.last_policy_id));
}

ReaderBase::ReaderBase(Participant& p, const std::string& topic, fdds::TopicDataType* type, QosClass qos,
                       const fdds::DataReaderQos* override_qos)
    : participant_(p), topic_name_(topic) {
  const std::string type_name = type->getName();  // p.topic() may discard `type`
  fdds::Topic* t = p.topic(topic, type);
  fdds::DataReaderQos q = override_qos ? *override_qos : p.reader_qos(qos);
  if (p.secure()) q.data_sharing().off();
  // Only match/QoS statuses reach the listener; data-available stays with the StatusCondition.
  fdds::StatusMask mask = fdds::StatusMask::subscription_matched();
  mask << fdds::StatusMask::requested_incompatible_qos();
  reader_ = p.subscriber()->create_datareader(t, q, this, mask);
  if (!reader_) {
    throw DdsError("DDS reader for " + topic + " with profile " + reader_profile(qos) + " could not be created");
  }
  if (p.tap() != nullptr) {
    tap_id_ = p.tap()->attach(topic, type_name, false, endpoint_qos(q.reliability(), q.durability(), q.history()));
    if (tap_id_ >= 0) tap_ = p.tap();
  }
}

ReaderBase::~ReaderBase() {
  reader_->set_listener(nullptr);
  participant_.subscriber()->delete_datareader(reader_);
}

bool ReaderBase::take_untyped(void* sample, fdds::SampleInfo& info) noexcept {
  if (reader_->take_next_sample(sample, &info) != RC::RETCODE_OK || !info.valid_data) return false;
  if (tap_ != nullptr) tap_->on_sample(tap_id_, sample);
  return true;
}

void ReaderBase::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) {
  status_.matched.store(s.current_count);
}

void ReaderBase::on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) {
  status_.incompatible_count.store(s.total_count);
  status_.last_incompatible_policy.store(static_cast<std::uint32_t>(s.last_policy_id));
}

}  // namespace lfc::dds
