lfc_test(test_sim_vehicle SOURCES test_vehicle_sim.cpp LIBS lfc::sim_core)
if(TARGET lfc::sim_io)
  lfc_test(test_sim_config SOURCES test_sim_config.cpp LIBS lfc::sim_io)
endif()
