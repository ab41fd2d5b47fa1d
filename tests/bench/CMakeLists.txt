# Unit tests of the benchmark's arithmetic and parsers (label unit), and a short smoke run of
# lfc-bench (label bench: not under the sanitizers) checking that every JSON field is produced.
lfc_test(test_bench_core SOURCES test_us_histogram.cpp test_cyclictest.cpp test_report.cpp test_stages.cpp test_flight_configs.cpp
         LIBS lfc::bench_core)
target_compile_definitions(test_bench_core PRIVATE LFC_BENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                   LFC_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

if(TARGET lfc-bench)
  add_test(NAME bench.lfc_bench.smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:lfc-bench> ${CMAKE_CURRENT_BINARY_DIR}/smoke.json)
  set_tests_properties(bench.lfc_bench.smoke PROPERTIES LABELS bench TIMEOUT 180)
  add_test(NAME bench.lfc_bench.bad_arguments
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_args_test.sh $<TARGET_FILE:lfc-bench>)
  set_tests_properties(bench.lfc_bench.bad_arguments PROPERTIES LABELS bench TIMEOUT 60)
endif()
# Stage B through lfcd on SocketCAN: labelled vcan too, so it runs in scripts/test's vcan stage;
# and on lfcd's in-memory bus (label bench: runs on any kernel, this host's included).
if(TARGET lfc-bench AND TARGET lfcd)
  add_test(NAME bench.lfc_bench.e2e_smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:lfc-bench> ${CMAKE_CURRENT_BINARY_DIR}/smoke_e2e.json
                   $<TARGET_FILE:lfcd> socketcan)
  set_tests_properties(bench.lfc_bench.e2e_smoke PROPERTIES LABELS "bench;vcan" TIMEOUT 300)
  add_test(NAME bench.lfc_bench.e2e_memory_smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:lfc-bench> ${CMAKE_CURRENT_BINARY_DIR}/smoke_e2e_memory.json
                   $<TARGET_FILE:lfcd> memory)
  set_tests_properties(bench.lfc_bench.e2e_memory_smoke PROPERTIES LABELS bench TIMEOUT 180)
  add_test(NAME bench.lfc_bench.e2e_mcast_smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:lfc-bench> ${CMAKE_CURRENT_BINARY_DIR}/smoke_e2e_mcast.json
                   $<TARGET_FILE:lfcd> mcast)
  set_tests_properties(bench.lfc_bench.e2e_mcast_smoke PROPERTIES LABELS bench TIMEOUT 180)
  if(TARGET lfc-sim AND TARGET lfc-topic)
    # Stage B flying: lfcd armed in MISSION on lfc-sim (mcast:217), landed at the end.
    add_test(NAME bench.lfc_bench.e2e_flying_smoke
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:lfc-bench> ${CMAKE_CURRENT_BINARY_DIR}/smoke_e2e_fly.json
                     $<TARGET_FILE:lfcd> fly $<TARGET_FILE:lfc-sim>)
    set_tests_properties(bench.lfc_bench.e2e_flying_smoke PROPERTIES LABELS bench TIMEOUT 240)
  endif()
endif()

# lfcd's stage stamps and in-memory CAN backend as the benchmark reads them (label unit).
if(TARGET lfc::lfcd)
  lfc_test(test_bench_stage_stamps SOURCES test_stage_stamps.cpp LIBS lfc::lfcd lfc::bench_core)
  target_compile_definitions(test_bench_stage_stamps PRIVATE LFC_TEST_LFCD_CONFIG="${PROJECT_SOURCE_DIR}/config/lfcd.yaml")
endif()
