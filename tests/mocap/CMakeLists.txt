lfc_test(test_mocap_filter SOURCES test_mocap_filter.cpp LIBS lfc::mocap)
