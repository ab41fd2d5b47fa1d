lfc_test(test_config SOURCES test_config.cpp LIBS lfc::common)
