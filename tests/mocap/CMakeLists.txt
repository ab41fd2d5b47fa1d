lfc_test(test_mocap_filter SOURCES test_mocap_filter.cpp LIBS lfc::mocap)
lfc_test(test_obstacle_bodies SOURCES test_obstacle_bodies.cpp LIBS lfc::mocap)
