# lfc::mcap: the MCAP writer and reader and the ros2 profile's text (topic names, QoS YAML,
# ros2idl layout). No DDS: lfc-topic (record, export) and lfcd's onboard logger both link it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)  # Debian's libzstd-dev (scripts/packages.txt)
add_library(lfc_mcap
  mcap.cpp
  ros2.cpp
)
add_library(lfc::mcap ALIAS lfc_mcap)
target_include_directories(lfc_mcap PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_mcap PRIVATE PkgConfig::ZSTD)
lfc_target_warnings(lfc_mcap)
