lfc_test(test_vcan_harness SOURCES test_vcan_harness.cpp LIBS lfc::can LABELS vcan TIMEOUT 60)
