lfc_test(test_rt_buffers SOURCES test_spsc_queue.cpp test_latest_value.cpp LIBS lfc::rt TIMEOUT 120)
lfc_test(test_rt_monitor SOURCES test_deadline_monitor.cpp LIBS lfc::rt TIMEOUT 120)
lfc_test(test_rt_thread SOURCES test_thread.cpp LIBS lfc::rt TIMEOUT 120)
lfc_test(test_rt_alloc_guard SOURCES test_alloc_guard.cpp LIBS lfc::rt lfc::rt_alloc_guard TIMEOUT 120)

# Benchmarks: a short run as a CTest entry labelled bench (no timing assertions); run the binary
# by hand for real figures: build/<dir>/bin/bench_rt
add_executable(bench_rt bench_rt.cpp)
target_link_libraries(bench_rt PRIVATE lfc::rt benchmark::benchmark)
lfc_target_warnings(bench_rt)
add_test(NAME bench_rt COMMAND bench_rt --benchmark_min_time=0.05)
set_tests_properties(bench_rt PROPERTIES LABELS bench TIMEOUT 300)
