add_library(lfc_scenario
  scenario.cpp
  runner.cpp
)
add_library(lfc::scenario ALIAS lfc_scenario)
target_include_directories(lfc_scenario PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_scenario PUBLIC lfc::model lfc::control lfc::guidance PRIVATE lfc::mocap)
lfc_target_warnings(lfc_scenario)

add_executable(lfc-scenario main.cpp)
target_link_libraries(lfc-scenario PRIVATE lfc::scenario)
lfc_target_warnings(lfc-scenario)
