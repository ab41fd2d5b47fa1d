# lfc_target_warnings(target): the project's own targets build with these warnings, as errors
# when LFC_WERROR is on (every preset in CMakePresets.json, so developers and CI; off for a
# plain `cmake -S . -B build`, so a packager's or user's build with another compiler or
# optimisation level is not stopped by a new warning). Generated code (fastddsgen output) and
# third-party headers are not held to them.
option(LFC_WERROR "Treat warnings in lfc's own targets as errors" OFF)
function(lfc_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wconversion -Wshadow)
  if(LFC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# lfc_test(name SOURCES ... LIBS ... [LABELS ...] [SERIAL]): a GoogleTest executable registered with CTest
# (SERIAL: its cases never run next to other tests),
# one CTest entry per test case so failures are named.
function(lfc_test name)
  cmake_parse_arguments(T "SERIAL" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  lfc_target_warnings(${name})
  # Tests find their own inputs in the checkout; the programs never do (config::data_dir()).
  # The path lives in one generated object (tests/source_dir.hpp declares it): as a -D on every
  # test file it would make each of them miss the compiler cache in another checkout.
  if(NOT TARGET lfc_test_source_dir)
    file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/lfc_test_source_dir.cpp
         CONTENT "extern \"C\" const char lfc_test_source_dir[] = \"${PROJECT_SOURCE_DIR}\";\n")
    add_library(lfc_test_source_dir OBJECT ${PROJECT_BINARY_DIR}/lfc_test_source_dir.cpp)
  endif()
  target_link_libraries(${name} PRIVATE lfc_test_source_dir)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT} RUN_SERIAL ${T_SERIAL})
endfunction()
include(GoogleTest)
