lfc_test(test_lfcd_config SOURCES test_config.cpp LIBS lfc::lfcd_core)
lfc_test(test_lfcd_sd_notify SOURCES test_sd_notify.cpp LIBS lfc::lfcd_core)
lfc_test(test_lfcd_bus_freshness SOURCES test_bus_freshness.cpp LIBS lfc::lfcd_core)

# systemd units and networkd files: `systemd-analyze verify` on the service (ExecStart pointed
# at a real executable), and every networkd Section.Key checked against systemd-networkd's table.
if(TARGET lfcd)
  set(lfcd_exe $<TARGET_FILE:lfcd>)
else()
  set(lfcd_exe /bin/true)
endif()
add_test(NAME lfcd.systemd_verify
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_systemd.sh ${PROJECT_SOURCE_DIR}/systemd ${lfcd_exe})
set_tests_properties(lfcd.systemd_verify PROPERTIES LABELS unit TIMEOUT 60)

# End to end (label vcan; run inside scripts/vcan-run): the paper's experiment flown by lfcd and
# lfc-sim over DDS and vcan0 (check_flight.sh asserts: no collision, landed, touchdown speed,
# no heap allocation in the RT loops), and the mocap-cut failsafe.
# lfc-sim and lfc-topic land in the same bin directory (lfc-sim is defined after this file).
if(TARGET lfcd)
  add_test(NAME lfcd.e2e.experiment_flight
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_flight.sh $<TARGET_FILE_DIR:lfcd> ${CMAKE_CURRENT_BINARY_DIR}/e2e-flight normal)
  set_tests_properties(lfcd.e2e.experiment_flight PROPERTIES LABELS vcan TIMEOUT 420)
  add_test(NAME lfcd.e2e.mocap_cut_failsafe
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_flight.sh $<TARGET_FILE_DIR:lfcd> ${CMAKE_CURRENT_BINARY_DIR}/e2e-mocap-cut mocap_cut)
  set_tests_properties(lfcd.e2e.mocap_cut_failsafe PROPERTIES LABELS vcan TIMEOUT 420)
  add_test(NAME lfcd.e2e.bad_config_exit_status
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_bad_config.sh $<TARGET_FILE:lfcd>)
  set_tests_properties(lfcd.e2e.bad_config_exit_status PROPERTIES LABELS unit TIMEOUT 60)
endif()
