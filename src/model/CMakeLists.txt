add_library(lfc_model
  check.cpp
  vehicle.cpp
  quadrotor.cpp
  mixer.cpp
)
add_library(lfc::model ALIAS lfc_model)
target_include_directories(lfc_model PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_model PUBLIC lfc::common Eigen3::Eigen)
lfc_target_warnings(lfc_model)
