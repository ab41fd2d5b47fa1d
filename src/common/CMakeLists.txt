add_library(lfc_common
  cli.cpp
  config.cpp
)
add_library(lfc::common ALIAS lfc_common)
target_include_directories(lfc_common PUBLIC ${PROJECT_SOURCE_DIR}/include)
# Eigen: attitude.hpp, eigen_edge.hpp; cli.hpp (command lines) and json.hpp (JSON documents) expose
# CLI11 and nlohmann-json.
target_link_libraries(lfc_common PUBLIC yaml-cpp Eigen3::Eigen CLI11::CLI11 nlohmann_json::nlohmann_json)
lfc_target_warnings(lfc_common)
# --version of every program (lfc::cli::configure).
target_compile_definitions(lfc_common PRIVATE LFC_VERSION="${PROJECT_VERSION}")
