lfc_test(test_msgs_pubsub SOURCES test_msgs_pubsub.cpp LIBS lfc::msgs)
