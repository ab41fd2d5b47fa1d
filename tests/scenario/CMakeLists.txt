lfc_test(test_scenario SOURCES test_scenario.cpp LIBS lfc::scenario TIMEOUT 300)
add_dependencies(test_scenario lfc-scenario)
target_compile_definitions(test_scenario PRIVATE LFC_SCENARIO_EXE="$<TARGET_FILE:lfc-scenario>")
