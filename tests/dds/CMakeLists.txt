lfc_test(test_msgs_pubsub SOURCES test_msgs_pubsub.cpp asan_options.cpp LIBS lfc::msgs)

# Pure cores, no DDS traffic.
lfc_test(test_dds_adapter SOURCES test_conversions.cpp test_dds_config.cpp
         LIBS lfc::dds_tools)

# DDS Security enclaves made by scripts/lfc-keystore (openssl in a shell), checked and refused.
lfc_test(test_dds_security SOURCES test_security.cpp asan_options.cpp LIBS lfc::dds_tools TIMEOUT 120)
target_compile_definitions(test_dds_security PRIVATE LFC_KEYSTORE_BIN="${PROJECT_SOURCE_DIR}/scripts/lfc-keystore")

# DDS traffic: in-process and with lfc-topic in other processes. Each CTest entry picks a domain
# from its pid (test_support.hpp).
# Serial: these discover and exchange samples between processes, and two CI runs lost every ack of
# CommandLink.ARepeatedRequestIsPassedOnOnceAndItsAckResent while other DDS tests ran beside it.
foreach(t test_dds_pubsub test_mocap_reader test_lfc_topic)
  lfc_test(${t} SOURCES ${t}.cpp asan_options.cpp LIBS lfc::dds_tools TIMEOUT 180 SERIAL)
  add_dependencies(${t} lfc-topic)
  target_compile_definitions(${t} PRIVATE
    LFC_TOPIC_BIN="$<TARGET_FILE:lfc-topic>"
    LFC_MCAP_READER_DIR="${PROJECT_SOURCE_DIR}/tests/mcap/mcap-reader")
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/mcap ${CMAKE_CURRENT_SOURCE_DIR})  # mcap_core.hpp
endforeach()
