lfc_test(test_vcan_harness SOURCES test_vcan_harness.cpp LIBS lfc::can LABELS vcan TIMEOUT 60)

# Pure protocol codec: no sockets, label unit.
lfc_test(test_dronecan_codec SOURCES test_dronecan_codec.cpp LIBS lfc::dronecan)
lfc_test(test_dronecan_transfer SOURCES test_dronecan_transfer.cpp LIBS lfc::dronecan)
lfc_test(test_dronecan_trackers SOURCES test_dronecan_trackers.cpp LIBS lfc::dronecan)
lfc_test(test_dsdl_signature SOURCES test_dsdl_signature.cpp LIBS lfc::dronecan)
target_compile_definitions(test_dsdl_signature PRIVATE LFC_DSDL_DIR="${PROJECT_SOURCE_DIR}/idl/dsdl")
