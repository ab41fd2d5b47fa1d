<?xml version="1.0" encoding="UTF-8"?>
<!--
  lfc's Fast DDS QoS profiles, loaded by lfcd and lfc-topic (dds.qos_file in the daemon's YAML).
  Profile names are the contract (include/lfc/dds/qos.hpp, docs/dds.md):
    lfc_participant                        the one participant per process
    lfc_stream_writer / lfc_stream_reader  poses, odometry, reference, setpoint, obstacles:
                                           best effort, volatile, keep last 1 (only the newest
                                           sample matters; a retransmission would arrive late)
    lfc_state_writer / lfc_state_reader    flight mode, health: reliable, transient local,
                                           keep last 1 (a late joiner gets the current value)
    lfc_command_writer / lfc_command_reader  commands and acks: reliable, keep last 16; the writer
                                           keeps its last 16 (transient local) but the reader is
                                           volatile, so the daemon never replays old commands; a
                                           tool that asks for transient local acks (lfc-topic pub)
                                           still gets an ack written before its reader matched
  Reader/writer compatibility: a best-effort reader matches any writer, so the mocap reader takes
  poses from reliable ROS 2 publishers too; a reliable reader (ros2 topic echo's default) does
  not match a best-effort writer - use "ros2 topic echo - -qos-reliability best_effort".
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="lfc_participant">
      <rtps>
        <name>lfc</name>
      </rtps>
    </participant>

    <data_writer profile_name="lfc_stream_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="lfc_stream_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="lfc_state_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="lfc_state_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <data_writer profile_name="lfc_command_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>16</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="lfc_command_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>16</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
