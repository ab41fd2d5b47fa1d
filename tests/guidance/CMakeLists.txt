lfc_test(test_guidance SOURCES test_guidance.cpp LIBS lfc::guidance)
# The test replaces the global operator new/delete with malloc/free to count allocations; GCC's
# heuristic cannot see that both sides are replaced together.
target_compile_options(test_guidance PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)

add_executable(bench_lfc bench_lfc.cpp)
target_link_libraries(bench_lfc PRIVATE lfc::guidance benchmark::benchmark)
lfc_target_warnings(bench_lfc)
add_test(NAME bench_lfc COMMAND bench_lfc --benchmark_min_time=0.01)
set_tests_properties(bench_lfc PROPERTIES LABELS bench TIMEOUT 120)
