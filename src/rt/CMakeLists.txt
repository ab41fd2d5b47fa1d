# lfc::rt: real-time runtime (threads, lock-free buffers, deadline monitor).
# No DDS or CAN dependency; spdlog only for start-up warnings.
add_library(lfc_rt
  alloc_guard.cpp
  deadline_monitor.cpp
  event.cpp
  histogram.cpp
  monitor_board.cpp
  thread.cpp
)
add_library(lfc::rt ALIAS lfc_rt)
target_include_directories(lfc_rt PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_rt PUBLIC lfc::common spdlog::spdlog Threads::Threads)
lfc_target_warnings(lfc_rt)

# lfc::rt_alloc_guard: the counting allocator (replaces operator new/delete and malloc). An
# OBJECT library so that linking it puts the replacement functions into the binary for sure
# (a static archive member would only be pulled in by an unresolved symbol). Link it into test
# binaries and, as an option, into the daemon; never into lfc::rt users that do not ask for it.
add_library(lfc_rt_alloc_guard OBJECT alloc_hooks.cpp)
add_library(lfc::rt_alloc_guard ALIAS lfc_rt_alloc_guard)
target_link_libraries(lfc_rt_alloc_guard PUBLIC lfc::rt)
lfc_target_warnings(lfc_rt_alloc_guard)
