lfc_test(test_lfcd_config SOURCES test_config.cpp LIBS lfc::lfcd_core)
lfc_test(test_lfcd_sd_notify SOURCES test_sd_notify.cpp LIBS lfc::lfcd_core)
lfc_test(test_lfcd_bus_freshness SOURCES test_bus_freshness.cpp LIBS lfc::lfcd_core)
lfc_test(test_lfcd_link_watch SOURCES test_link_watch.cpp LIBS lfc::lfcd_core)
# The 10 Hz supervisor's decisions and the run's statistics document (no thread, no DDS).
if(TARGET lfc::lfcd)
  lfc_test(test_lfcd_supervisor SOURCES test_supervisor.cpp LIBS lfc::lfcd)
endif()

# The onboard flight logger through its tap (no DDS), its files read by lfc::mcap and @mcap/core.
if(TARGET lfc::lfcd)
  lfc_test(test_lfcd_flight_logger SOURCES test_flight_logger.cpp LIBS lfc::lfcd lfc::mcap)
  target_include_directories(test_lfcd_flight_logger PRIVATE ${PROJECT_SOURCE_DIR}/tests/mcap ${PROJECT_SOURCE_DIR}/tests/dds)
  target_compile_definitions(test_lfcd_flight_logger PRIVATE LFC_MCAP_READER_DIR="${PROJECT_SOURCE_DIR}/tests/mcap/mcap-reader")
endif()

# One test file per RT thread's stage: the stage driven by hand, on the shipped configuration
# (config/lfcd.yaml, loaded through lfc::lfcd for its mission and vehicle).
if(TARGET lfc::lfcd)
  lfc_test(test_lfcd_reference_stage SOURCES test_reference_stage.cpp LIBS lfc::lfcd)
  lfc_test(test_lfcd_position_stage SOURCES test_position_stage.cpp LIBS lfc::lfcd)
  lfc_test(test_lfcd_output_stage SOURCES test_output_stage.cpp LIBS lfc::lfcd)
  lfc_test(test_lfcd_bus_health_stage SOURCES test_bus_health_stage.cpp LIBS lfc::lfcd)
  # A fleet vehicle: its configuration, the neighbour table, the stale rule, the common start.
  lfc_test(test_lfcd_fleet SOURCES test_fleet.cpp LIBS lfc::lfcd)
  # The command thread validates against the configured dds.commands, not the defaults.
  lfc_test(test_lfcd_command_io SOURCES test_command_io.cpp LIBS lfc::lfcd)
endif()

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

# End to end (label vcan: run inside scripts/vcan-run, natively or in the QEMU guest):
# SIL flights of lfcd and lfc-sim as two processes over DDS and vcan0, one per failure case, each
# judged by e2e/check_flight.sh (see its header for what each asserts). Serial: they share vcan0
# and the DDS domain.
if(TARGET lfcd AND "sim" IN_LIST LFC_COMPONENTS AND TARGET lfc-topic AND TARGET lfc-can)  # lfc-sim: tests/sim comes later
  foreach(kind normal mocap_cut esc_lost kill daemon_killed sim_restart body_obstacle)
    add_test(NAME lfcd.e2e.flight.${kind}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_flight.sh $<TARGET_FILE_DIR:lfcd>
              ${CMAKE_CURRENT_BINARY_DIR}/e2e-${kind} ${kind})
    set_tests_properties(lfcd.e2e.flight.${kind} PROPERTIES LABELS vcan TIMEOUT 420 RUN_SERIAL TRUE)
  endforeach()
  # The fault matrix (docs/fault-matrix.md): one flight per row, each judged by check_flight.sh.
  # Here, on vcan0, the rows whose fault is of SocketCAN or the kernel's CAN interface (ip link,
  # cangen); every other row flies natively over the DroneCAN UDP bus below (label sil), once per
  # CI run: the guest's flights are real time, and all of them would not fit in 30 minutes.
  set(matrix_tests lfcd.e2e.flight.mocap_cut lfcd.e2e.flight.esc_lost lfcd.e2e.flight.kill
                   lfcd.e2e.flight.daemon_killed)
  foreach(row link_200ms link_3s link_recreate flood_5s)
    list(APPEND matrix_tests lfcd.e2e.fault.${row})
    add_test(NAME lfcd.e2e.fault.${row}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_flight.sh $<TARGET_FILE_DIR:lfcd>
              ${CMAKE_CURRENT_BINARY_DIR}/e2e-fault-${row} ${row})
    set_tests_properties(lfcd.e2e.fault.${row} PROPERTIES LABELS vcan TIMEOUT 300 RUN_SERIAL TRUE)
  endforeach()
  # The same flights natively, on any kernel (label sil, scripts/test sil): lfcd and lfc-sim on
  # the DroneCAN UDP multicast bus mcast:15 (not the unit tests' 200..219) at the shipped
  # configuration. Those that need a SocketCAN tool are left out: kill and daemon_killed judge
  # candump's kernel stamps; normal flies without cangen's noise frames. The SocketCAN flights
  # above stay: they prove the product's path.
  foreach(kind normal mocap_cut esc_lost sim_restart body_obstacle)
    add_test(NAME lfcd.sil.flight.${kind}
      COMMAND ${CMAKE_COMMAND} -E env LFC_SIL_CAN=mcast:15
              ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_flight.sh $<TARGET_FILE_DIR:lfcd>
              ${CMAKE_CURRENT_BINARY_DIR}/sil-${kind} ${kind})
    set_tests_properties(lfcd.sil.flight.${kind} PROPERTIES LABELS sil TIMEOUT 420 RUN_SERIAL TRUE)
  endforeach()
  # The fault matrix's other rows (faults of the vehicle, of mocap and of lfcd's CPU, the geofence,
  # the kills, and the rows of output_mode motors), natively on the same bus.
  foreach(row ahrs_150ms ahrs_1s ahrs_5s fc_silent mocap_50hz mocap_jitter mocap_150ms cpu_hog_300ms
              geofence_push kill_takeoff kill_land ahrs_150ms_motors ahrs_1s_motors ahrs_5s_motors esc_error_motors)
    list(APPEND matrix_tests lfcd.sil.fault.${row})
    add_test(NAME lfcd.sil.fault.${row}
      COMMAND ${CMAKE_COMMAND} -E env LFC_SIL_CAN=mcast:15
              ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_flight.sh $<TARGET_FILE_DIR:lfcd>
              ${CMAKE_CURRENT_BINARY_DIR}/sil-fault-${row} ${row})
    set_tests_properties(lfcd.sil.fault.${row} PROPERTIES LABELS sil TIMEOUT 300 RUN_SERIAL TRUE)
  endforeach()
  # A fleet on separate hosts (scripts/fleet): three network namespaces joined by a bridge, each
  # with its own lfcd and lfc-sim on its own DroneCAN UDP bus (mcast:61..63), flown by fleet
  # commands from a fourth (the ground station) over DDS across the bridge: the triangle past
  # the obstacle. Asserts (the script's exit status) the refusals (a fleet command naming an
  # unknown vehicle, a vehicle's own start_trajectory), every command accepted by every vehicle,
  # no collision (vehicle-obstacle and vehicle-vehicle, from the simulators' truth) and every
  # vehicle landed and DISARMED. Needs root (ip netns). About 80 s.
  add_test(NAME lfcd.sil.fleet
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/fleet --vehicles 3 --bin $<TARGET_FILE_DIR:lfcd>
            --out ${CMAKE_CURRENT_BINARY_DIR}/sil-fleet)
  set_tests_properties(lfcd.sil.fleet PROPERTIES LABELS sil TIMEOUT 300 RUN_SERIAL TRUE)
  # A neighbour gone silent: c's lfcd killed (SIGKILL) 10 s into a 20 s mission. Asserts a and b
  # log c stale (kept as an obstacle, never dropped) and fly on, c's flight controller lands it
  # by itself, nothing collides, and a and b land and disarm. About 60 s.
  add_test(NAME lfcd.sil.fleet_stale
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/fleet --vehicles 3 --bin $<TARGET_FILE_DIR:lfcd> --mission-s 20
            --kill-daemon c:10 --out ${CMAKE_CURRENT_BINARY_DIR}/sil-fleet-stale)
  set_tests_properties(lfcd.sil.fleet_stale PROPERTIES LABELS sil TIMEOUT 300 RUN_SERIAL TRUE)
  # The matrix's table names exactly these flights (and check_flight.sh describes each kind).
  add_test(NAME lfcd.fault_matrix_doc
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_fault_matrix_doc.sh ${PROJECT_SOURCE_DIR}/docs/fault-matrix.md ${matrix_tests})
  set_tests_properties(lfcd.fault_matrix_doc PROPERTIES LABELS unit TIMEOUT 30)
endif()

# lfc-can dump on the DroneCAN UDP bus decodes what a running lfcd sends (label unit: any kernel).
if(TARGET lfcd AND TARGET lfc-can)
  add_test(NAME lfcd.e2e.mcast_dump COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_mcast_dump.sh $<TARGET_FILE_DIR:lfcd>)
  set_tests_properties(lfcd.e2e.mcast_dump PROPERTIES LABELS unit TIMEOUT 60)
endif()

if(TARGET lfcd)
  add_test(NAME lfcd.e2e.bad_config_exit_status
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_bad_config.sh $<TARGET_FILE:lfcd>)
  set_tests_properties(lfcd.e2e.bad_config_exit_status PROPERTIES LABELS unit TIMEOUT 60)
endif()

# DDS Security end to end (issue 19): lfcd, lfc-topic and lfc-sim with enclaves of a keystore made
# by scripts/lfc-keystore; every refusal in another process, a fleet vehicle's grants too (label
# unit: UDP DroneCAN mcast:30-33, DDS domains 150-153, any kernel).
if(TARGET lfcd AND "sim" IN_LIST LFC_COMPONENTS AND TARGET lfc-topic)
  add_test(NAME lfcd.e2e.dds_security
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_dds_security.sh $<TARGET_FILE_DIR:lfcd>
            ${PROJECT_SOURCE_DIR}/scripts/lfc-keystore)
  set_tests_properties(lfcd.e2e.dds_security PROPERTIES LABELS unit TIMEOUT 300 RUN_SERIAL TRUE)
endif()
# ... and no command payload in the clear on the wire (tcpdump on lo, UDP only; it fails
# without tcpdump or the right to capture).
if(TARGET lfcd AND TARGET lfc-topic)
  add_test(NAME lfcd.e2e.dds_security_wire
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/check_dds_security_wire.sh $<TARGET_FILE_DIR:lfcd>
            ${PROJECT_SOURCE_DIR}/scripts/lfc-keystore)
  set_tests_properties(lfcd.e2e.dds_security_wire PROPERTIES LABELS unit TIMEOUT 180 RUN_SERIAL TRUE)
endif()
