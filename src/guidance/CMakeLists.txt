add_library(lfc_guidance
  trajectory.cpp
  obstacle.cpp
  lfc_generator.cpp
)
add_library(lfc::guidance ALIAS lfc_guidance)
target_include_directories(lfc_guidance PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_guidance PUBLIC lfc::model)
lfc_target_warnings(lfc_guidance)
