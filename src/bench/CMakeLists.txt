# lfc-bench: the latency benchmark (docs/benchmarks.md). Needs the RT runtime and DDS.
if(TARGET lfc::rt AND TARGET lfc::dds)
  add_executable(lfc-bench
    main.cpp
    histogram.cpp
    process.cpp
    cyclictest.cpp
    dds_hop.cpp
    wakeup.cpp
    report.cpp
  )
  target_link_libraries(lfc-bench PRIVATE lfc::rt lfc::dds lfc::common lfc::rt_alloc_guard Threads::Threads)
  target_compile_definitions(lfc-bench PRIVATE LFC_BENCH_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/lfcd.yaml")
  lfc_target_warnings(lfc-bench)
endif()
