# lfcd: the companion-computer daemon. lfc_lfcd_core holds what does not need the I/O components
# (configuration schema, systemd notification); the executable is the composition root.
add_library(lfc_lfcd_core
  config.cpp
  link_watch.cpp
  sd_notify.cpp
)
add_library(lfc::lfcd_core ALIAS lfc_lfcd_core)
target_include_directories(lfc_lfcd_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
# lfc::dronecan: the pure bus naming of can.interface (mcast:B), checked at load time.
target_link_libraries(lfc_lfcd_core PUBLIC lfc::common lfc::flight lfc::dronecan)
lfc_target_warnings(lfc_lfcd_core)

# The pure stages of the four RT threads (src/lfcd/threads/<thread>/*_stage.*): what each
# thread computes, as step(inputs, now) -> outputs, with no thread, buffer, clock or DDS. Their
# unit tests (tests/lfcd/test_*_stage.cpp) drive them directly. They take StageConfig
# (lfc/lfcd/stage_config.hpp): no DDS, no thread set-up.
if(TARGET lfc::can AND TARGET lfc::scenario AND TARGET lfc::command AND TARGET lfc::mocap)
  add_library(lfc_lfcd_stages
    fleet.cpp
    threads/reference_generator/reference_stage.cpp
    threads/position_loop/position_stage.cpp
    threads/can_interface/output_stage.cpp
    threads/can_interface/bus_health_stage.cpp
  )
  add_library(lfc::lfcd_stages ALIAS lfc_lfcd_stages)
  target_include_directories(lfc_lfcd_stages PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lfc_lfcd_stages PUBLIC lfc::lfcd_core lfc::flight lfc::control lfc::guidance lfc::model
                                               lfc::scenario lfc::can lfc::command lfc::mocap)
  lfc_target_warnings(lfc_lfcd_stages)
endif()

# The daemon: its threads (src/lfcd/threads/<stage>/), its non-RT I/O (src/lfcd/io/), the 10 Hz
# supervisor and the run's statistics (src/lfcd/supervisor/), the onboard flight logger
# (src/lfcd/logger/: lfc::mcap, not the tools' lfc::dds_tools) and the composition root
# (main.cpp). Needs every I/O component.
if(TARGET lfc::rt AND TARGET lfc::dds AND TARGET lfc::can AND TARGET lfc::scenario)
  add_library(lfc_lfcd
    daemon_config.cpp
    threads/mocap_input/mocap_input.cpp
    threads/reference_generator/reference_generator.cpp
    threads/position_loop/position_loop.cpp
    threads/can_interface/can_interface.cpp
    threads/can_interface/memory_listener.cpp
    threads/can_interface/stage_stamps.cpp
    io/command_io.cpp
    io/telemetry.cpp
    supervisor/supervisor.cpp
    supervisor/run_stats.cpp
    logger/flight_logger.cpp
  )
  add_library(lfc::lfcd ALIAS lfc_lfcd)
  target_include_directories(lfc_lfcd PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lfc_lfcd PUBLIC lfc::lfcd_core lfc::lfcd_stages lfc::rt lfc::dds lfc::can lfc::scenario lfc::control
                                        lfc::guidance lfc::model lfc::mcap lfc::msg_idl spdlog::spdlog Threads::Threads)
  lfc_target_warnings(lfc_lfcd)

  add_executable(lfcd main.cpp)
  target_link_libraries(lfcd PRIVATE lfc::lfcd lfc::rt_alloc_guard)
  lfc_target_warnings(lfcd)
endif()
