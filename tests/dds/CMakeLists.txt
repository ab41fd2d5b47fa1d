lfc_test(test_msgs_pubsub SOURCES test_msgs_pubsub.cpp LIBS lfc::msgs)

# Pure cores, no DDS traffic.
lfc_test(test_mocap_filter SOURCES test_mocap_filter.cpp LIBS lfc::dds)
