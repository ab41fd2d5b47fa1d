lfc_test(test_lfcd_config SOURCES test_config.cpp LIBS lfc::lfcd_core)
lfc_test(test_lfcd_sd_notify SOURCES test_sd_notify.cpp LIBS lfc::lfcd_core)

# systemd units and networkd files: `systemd-analyze verify` on the service (ExecStart pointed
# at a real executable), and every networkd Section.Key checked against systemd-networkd's table.
add_test(NAME lfcd.systemd_verify
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_systemd.sh ${PROJECT_SOURCE_DIR}/systemd)
set_tests_properties(lfcd.systemd_verify PROPERTIES LABELS unit TIMEOUT 60)
