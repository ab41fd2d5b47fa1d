# Self-tests of scripts/vcan-run: a failing command, a missing status or zero tests are never a
# pass; the guest kernel's cache is filled once, reused, and made again when incomplete. They boot the guest themselves (natively they use the host's vcan), so they carry the
# label harness, not vcan.
foreach(case_name environment exit_status zero_tests timeout kernel_cache)
  add_test(NAME harness.vcan_run.${case_name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_run_test.sh ${case_name} ${CMAKE_BINARY_DIR})
  set_tests_properties(harness.vcan_run.${case_name} PROPERTIES LABELS harness TIMEOUT 180)
endforeach()
