add_library(lfc_can
  socketcan.cpp
)
add_library(lfc::can ALIAS lfc_can)
target_include_directories(lfc_can PUBLIC ${PROJECT_SOURCE_DIR}/include)
lfc_target_warnings(lfc_can)
