#include "discovery.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

namespace lfc::dds::tool {

using eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

void Discovery::on_publisher_discovery(fdds::DomainParticipant*, WriterDiscoveryInfo&& info) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto& d = info.info;
  if (info.status == WriterDiscoveryInfo::REMOVED_WRITER) {
    endpoints_.erase(d.guid());
    return;
  }
  Endpoint e;
  e.topic = d.topicName().to_string();
  e.type = d.typeName().to_string();
  e.writer = true;
  e.reliable = d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = d.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  endpoints_[d.guid()] = e;
}

void Discovery::on_subscriber_discovery(fdds::DomainParticipant*, ReaderDiscoveryInfo&& info) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto& d = info.info;
  if (info.status == ReaderDiscoveryInfo::REMOVED_READER) {
    endpoints_.erase(d.guid());
    return;
  }
  Endpoint e;
  e.topic = d.topicName().to_string();
  e.type = d.typeName().to_string();
  e.writer = false;
  e.reliable = d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = d.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  endpoints_[d.guid()] = e;
}

void Discovery::on_inconsistent_topic(fdds::Topic* topic, fdds::InconsistentTopicStatus) {
  const std::lock_guard<std::mutex> lock(mutex_);
  inconsistent_.push_back(topic ? topic->get_name() : std::string("?"));
}

std::vector<TopicSummary> Discovery::topics() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, TopicSummary> by_name;
  for (const auto& [guid, e] : endpoints_) {
    TopicSummary& t = by_name[e.topic];
    t.topic = e.topic;
    if (std::find(t.types.begin(), t.types.end(), e.type) == t.types.end()) t.types.push_back(e.type);
    if (e.writer) {
      ++t.publishers;
      t.any_reliable_writer = t.any_reliable_writer || e.reliable;
      t.any_transient_local_writer = t.any_transient_local_writer || e.transient_local;
    } else {
      ++t.subscribers;
    }
  }
  std::vector<TopicSummary> out;
  for (auto& [name, t] : by_name) out.push_back(t);
  return out;
}

bool Discovery::find(const std::string& topic, TopicSummary& out) const {
  for (const auto& t : topics()) {
    if (t.topic == topic) {
      out = t;
      return true;
    }
  }
  return false;
}

bool Discovery::wait_for_writer(const std::string& topic, double timeout_s) const {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    TopicSummary t;
    if (find(topic, t) && t.publishers > 0) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::vector<std::string> Discovery::inconsistent_topics() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return inconsistent_;
}

std::vector<Endpoint> Discovery::writers_of(const std::string& topic) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Endpoint> out;
  for (const auto& [guid, e] : endpoints_) {
    if (e.writer && e.topic == topic) out.push_back(e);
  }
  return out;
}

}  // namespace lfc::dds::tool
