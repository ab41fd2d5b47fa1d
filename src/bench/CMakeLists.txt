# lfc-bench: the latency benchmark (docs/benchmarks.md). lfc_bench_core holds the parts without
# DDS or threads (histograms, cyclictest's output, child processes, the report) so unit tests
# link only those; the executable adds the DDS hop and the RT-loop probes.
add_library(lfc_bench_core STATIC
  us_histogram.cpp
  process.cpp
  cyclictest.cpp
  report.cpp
  stages.cpp
  flight.cpp
)
add_library(lfc::bench_core ALIAS lfc_bench_core)
target_include_directories(lfc_bench_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lfc_bench_core PUBLIC lfc::common)  # json.hpp, cli.hpp
lfc_target_warnings(lfc_bench_core)

if(TARGET lfc::rt AND TARGET lfc::dds AND TARGET lfc::can)
  add_executable(lfc-bench
    main.cpp
    dds_hop.cpp
    wakeup.cpp
    e2e.cpp
  )
  target_link_libraries(lfc-bench PRIVATE lfc::bench_core lfc::rt lfc::dds lfc::can lfc::common lfc::rt_alloc_guard
                                          Threads::Threads)
  lfc_target_warnings(lfc-bench)
endif()
