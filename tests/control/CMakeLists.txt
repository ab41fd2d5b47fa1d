lfc_test(test_control SOURCES test_control.cpp LIBS lfc::control)
