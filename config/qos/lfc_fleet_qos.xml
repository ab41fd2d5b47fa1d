<?xml version="1.0" encoding="UTF-8"?>
<!--
  lfc's Fast DDS QoS profiles for a fleet of vehicles on one machine, each vehicle in its own
  network namespace (scripts/fleet): the profiles of lfc_qos.xml (same names, same QoS) with
  UDPv4 as the only transport and data sharing OFF on every reader and writer.
  Why (../shared/reference/namespaces-and-multicast.md, Fast DDS 2.9.1): Fast DDS decides "same
  host" from a 16-bit hash of the non-loopback IPv4 addresses, and two namespaces' addresses can
  hash alike; it then talks shared memory across them (/dev/shm is the machine's), bypassing the
  bridge. With shared memory and data sharing off, every sample crosses the namespaces' veth
  links and the bridge, as it would cross the lab network between vehicles.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>lfc_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="lfc_participant">
      <rtps>
        <name>lfc</name>
        <userTransports>
          <transport_id>lfc_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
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
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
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
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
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
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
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
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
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
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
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
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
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
