#pragma once
// lfc-topic's view of the domain: every remote writer and reader seen through the builtin
// discovery callbacks (DomainParticipantListener on_publisher_discovery /
// on_subscriber_discovery), with topic, type and the QoS that matters for matching.
// Callbacks run on Fast DDS threads; snapshot() copies under a mutex. Tool code, not RT.

#include "lfc/dds/entities.hpp"

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace lfc::dds::tool {

struct Endpoint {
  std::string topic;
  std::string type;
  bool writer = false;
  bool reliable = false;
  bool transient_local = false;
};

struct TopicSummary {
  std::string topic;
  std::vector<std::string> types;  // more than one: a type mismatch on the domain
  int publishers = 0;
  int subscribers = 0;
  bool any_reliable_writer = false;
  bool any_transient_local_writer = false;
};

class Discovery : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_inconsistent_topic(fdds::Topic* topic, fdds::InconsistentTopicStatus status) override;

  [[nodiscard]] std::vector<TopicSummary> topics() const;
  /// The topic's summary, or nullptr-like empty optional when never seen.
  [[nodiscard]] bool find(const std::string& topic, TopicSummary& out) const;
  /// Waits until a writer of `topic` is seen or timeout_s passes.
  bool wait_for_writer(const std::string& topic, double timeout_s) const;
  [[nodiscard]] std::vector<std::string> inconsistent_topics() const;
  /// Every remote writer of `topic` seen now (for the QoS each offers).
  [[nodiscard]] std::vector<Endpoint> writers_of(const std::string& topic) const;

 private:
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, Endpoint> endpoints_;
  std::vector<std::string> inconsistent_;
};

}  // namespace lfc::dds::tool
