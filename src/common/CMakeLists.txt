add_library(lfc_common
  config.cpp
)
add_library(lfc::common ALIAS lfc_common)
target_include_directories(lfc_common PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_common PUBLIC yaml-cpp Eigen3::Eigen)  # Eigen: lfc/common/attitude.hpp
lfc_target_warnings(lfc_common)
# Where the config/ folder lives, for tools that resolve names like "ardrone2".
target_compile_definitions(lfc_common PUBLIC LFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
