// The first generated type crosses Fast DDS: a PoseStamped published on a topic named the ROS 2
// way is received with every field intact.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <thread>
#include <unistd.h>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;

TEST(MsgsPubSub, PoseStampedRoundTripsWithRos2TypeName) {
  const auto domain = static_cast<fdds::DomainId_t>(100 + ::getpid() % 100);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT);
  ASSERT_NE(p, nullptr);
  fdds::TypeSupport type(new geometry_msgs::msg::PoseStampedPubSubType());
  EXPECT_EQ(type.get_type_name(), "geometry_msgs::msg::dds_::PoseStamped_");
  ASSERT_EQ(type.register_type(p), ReturnCode_t::RETCODE_OK);
  fdds::Topic* topic = p->create_topic("rt/lfc_test/pose", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  fdds::Publisher* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  fdds::DataReader* reader = sub->create_datareader(topic, rq);
  fdds::DataWriter* writer = pub->create_datawriter(topic, wq);
  ASSERT_NE(reader, nullptr);
  ASSERT_NE(writer, nullptr);

  geometry_msgs::msg::PoseStamped out;
  out.header().stamp().sec(1702000000);
  out.header().stamp().nanosec(123456789u);
  out.header().frame_id("world");
  out.pose().position().x(1.25);
  out.pose().position().y(-0.5);
  out.pose().position().z(1.5);
  out.pose().orientation().w(0.5);
  out.pose().orientation().z(-0.5);
  ASSERT_TRUE(writer->write(&out));

  geometry_msgs::msg::PoseStamped in;
  fdds::SampleInfo info;
  bool got = false;
  for (int i = 0; i < 500 && !got; ++i) {
    got = reader->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK && info.valid_data;
    if (!got) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(got) << "no sample within 5 s";
  EXPECT_EQ(in.header().stamp().sec(), 1702000000);
  EXPECT_EQ(in.header().stamp().nanosec(), 123456789u);
  EXPECT_EQ(in.header().frame_id(), "world");
  EXPECT_DOUBLE_EQ(in.pose().position().x(), 1.25);
  EXPECT_DOUBLE_EQ(in.pose().position().y(), -0.5);
  EXPECT_DOUBLE_EQ(in.pose().position().z(), 1.5);
  EXPECT_DOUBLE_EQ(in.pose().orientation().w(), 0.5);
  EXPECT_DOUBLE_EQ(in.pose().orientation().z(), -0.5);

  p->delete_contained_entities();
  factory->delete_participant(p);
}
