# The MCAP writer and reader and the ros2 profile's text, alone (no DDS), checked by lfc's own
# reader and by the independent one (mcap_core.hpp: @mcap/core on Node.js).
lfc_test(test_mcap SOURCES test_mcap.cpp test_ros2_profile.cpp LIBS lfc::mcap)
target_include_directories(test_mcap PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds)  # test_support.hpp: run()
target_compile_definitions(test_mcap PRIVATE LFC_MCAP_READER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/mcap-reader")
