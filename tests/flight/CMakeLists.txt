lfc_test(test_flight_state_machine SOURCES test_state_machine.cpp LIBS lfc::flight)
lfc_test(test_flight_level_descent SOURCES test_level_descent.cpp LIBS lfc::flight)
