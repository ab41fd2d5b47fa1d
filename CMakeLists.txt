cmake_minimum_required(VERSION 3.25)
project(lfc VERSION 0.1.0 LANGUAGES C CXX)

# lfc: an obstacle-aware leader-follower-consensus flight stack for a quadrotor's companion
# computer. One library target per component; pure cores (model, control, guidance, protocol
# codecs) are kept apart from the I/O adapters (rt threads, SocketCAN, DDS).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable (daemon, tools, tests) lands in build/<preset>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Installed like any Debian software: /usr/bin, /etc/lfc, /usr/share/lfc (cmake/LfcInstall.cmake).
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(LfcOptions)
include(LfcInstall)
include(LfcWarnings)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)  # every JSON document the programs write
find_package(CLI11 REQUIRED)               # every program's command line
find_package(OpenSSL 3 REQUIRED)           # DDS Security enclave checks (src/dds/security.cpp)
include(LfcIdl)

enable_testing()

# Components, in dependency order. A developer working on a few components can configure with
# -DLFC_COMPONENTS="common;model" to build only those (and must list their dependencies).
set(LFC_ALL_COMPONENTS common model control guidance scenario rt can mocap mcap command dds topic flight lfcd sim bench)
set(LFC_COMPONENTS "all" CACHE STRING "Components to build ('all' or a list)")
if(LFC_COMPONENTS STREQUAL "all")
  set(LFC_COMPONENTS ${LFC_ALL_COMPONENTS})
endif()

foreach(component IN LISTS LFC_ALL_COMPONENTS)
  if(component IN_LIST LFC_COMPONENTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${component}/CMakeLists.txt)
    add_subdirectory(src/${component})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${component}/CMakeLists.txt)
      add_subdirectory(tests/${component})
    endif()
  endif()
endforeach()

add_subdirectory(tests/harness)
add_subdirectory(tests/install)
lfc_install_rules()
