# lfc::flight: the flight state machine, failsafe policy and blind-descent thrust. Pure: no
# threads, no I/O; every step function is RT-safe.
add_library(lfc_flight
  state_machine.cpp
  level_descent.cpp
)
add_library(lfc::flight ALIAS lfc_flight)
target_include_directories(lfc_flight PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_flight PUBLIC lfc::common Eigen3::Eigen)  # common: the config key tables
lfc_target_warnings(lfc_flight)
