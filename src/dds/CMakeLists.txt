# lfc::dds: the DDS adapters lfcd links (mocap reader, commands, obstacles, telemetry, entities,
# conversions). DDS types generated from idl/ at build time (nothing generated is committed).
set(LFC_MSG_IDL
  builtin_interfaces/msg/Time.idl
  std_msgs/msg/Header.idl
  geometry_msgs/msg/Point.idl
  geometry_msgs/msg/Quaternion.idl
  geometry_msgs/msg/Pose.idl
  geometry_msgs/msg/PoseStamped.idl
  geometry_msgs/msg/Vector3.idl
  geometry_msgs/msg/Twist.idl
  geometry_msgs/msg/PoseWithCovariance.idl
  geometry_msgs/msg/TwistWithCovariance.idl
  nav_msgs/msg/Odometry.idl
  lfc_msgs/msg/Obstacle.idl
  lfc_msgs/msg/ObstacleArray.idl
  lfc_msgs/msg/Command.idl
  lfc_msgs/msg/CommandAck.idl
  lfc_msgs/msg/Reference.idl
  lfc_msgs/msg/PositionSetpoint.idl
  lfc_msgs/msg/FlightMode.idl
  lfc_msgs/msg/ThreadStatus.idl
  lfc_msgs/msg/CanNodeStatus.idl
  lfc_msgs/msg/EscStatus.idl
  lfc_msgs/msg/MocapStatus.idl
  lfc_msgs/msg/Health.idl
)
lfc_idl_library(lfc_msgs IDL ${LFC_MSG_IDL})
add_library(lfc::msgs ALIAS lfc_msgs)

add_library(lfc_dds
  conversions.cpp
  config.cpp
  entities.cpp
  mocap_reader.cpp
  command_subscriber.cpp
  telemetry_publisher.cpp
  obstacle_input.cpp
  security.cpp
)
add_library(lfc::dds ALIAS lfc_dds)
target_include_directories(lfc_dds PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_dds PUBLIC lfc::msgs lfc::mocap lfc::command lfc::common Eigen3::Eigen Threads::Threads
  PRIVATE OpenSSL::Crypto)  # enclave checks (security.cpp)
lfc_target_warnings(lfc_dds)
# Where config/qos/ lives, for the default profile path.

# The message list, for src/topic (the IDL text that lfc-topic embeds in recordings).
set(LFC_MSG_IDL ${LFC_MSG_IDL} PARENT_SCOPE)
