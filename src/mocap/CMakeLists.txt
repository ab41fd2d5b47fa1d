# lfc::mocap: the mocap input's arithmetic, pure (no DDS, no clock reads): frame conversion,
# stamp mapping, validation, the velocity Kalman filter, latency compensation, the rate monitor,
# and the configuration they share; the obstacle bodies' tracks and their merge with the
# ObstacleArray (obstacle_bodies.cpp). The DDS adapters (lfc::dds::MocapReader, ObstacleInput) feed it.
add_library(lfc_mocap
  filter.cpp
  config.cpp
  obstacle_bodies.cpp
)
add_library(lfc::mocap ALIAS lfc_mocap)
target_include_directories(lfc_mocap PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_mocap PUBLIC lfc::common Eigen3::Eigen)
lfc_target_warnings(lfc_mocap)
