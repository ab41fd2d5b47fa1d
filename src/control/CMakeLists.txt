add_library(lfc_control
  saturated_pid.cpp
  attitude_controller.cpp
  position_controller.cpp
)
add_library(lfc::control ALIAS lfc_control)
target_include_directories(lfc_control PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_control PUBLIC lfc::model)
lfc_target_warnings(lfc_control)
