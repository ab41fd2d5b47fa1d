# lfc-sim: the simulated vehicle (plant, onboard attitude loop, ESCs, ground) and mocap system,
# a separate process talking to lfcd only over DDS and SocketCAN.
add_library(lfc_sim_core
  vehicle_sim.cpp
)
add_library(lfc::sim_core ALIAS lfc_sim_core)
target_include_directories(lfc_sim_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_sim_core PUBLIC lfc::model lfc::control)
lfc_target_warnings(lfc_sim_core)

if(TARGET lfc::dds AND TARGET lfc::scenario AND TARGET lfc::dronecan)
  add_library(lfc_sim_io
    config.cpp
    sim_bus.cpp
  )
  add_library(lfc::sim_io ALIAS lfc_sim_io)
  target_include_directories(lfc_sim_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(lfc_sim_io PUBLIC lfc::sim_core lfc::scenario lfc::dronecan lfc::can lfc::dds)
  lfc_target_warnings(lfc_sim_io)

  add_executable(lfc-sim main.cpp)
  target_link_libraries(lfc-sim PRIVATE lfc::sim_io Threads::Threads)
  lfc_target_warnings(lfc-sim)
endif()
