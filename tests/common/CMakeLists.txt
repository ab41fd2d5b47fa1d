lfc_test(test_config SOURCES test_config.cpp LIBS lfc::common)
lfc_test(test_cli SOURCES test_cli.cpp LIBS lfc::common)
