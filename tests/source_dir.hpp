#pragma once
// The checkout's path, for tests that read their inputs (configuration, scenarios, scripts) from
// the source tree. Defined in one object that CMake generates (lfc_test() in
// cmake/LfcWarnings.cmake), so no test file is compiled with the path in its command line.

extern "C" const char lfc_test_source_dir[];
#define LFC_SOURCE_DIR (lfc_test_source_dir)
