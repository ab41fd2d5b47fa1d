# DDS types generated from idl/ at build time (nothing generated is committed).
lfc_idl_library(lfc_msgs IDL
  builtin_interfaces/msg/Time.idl
  std_msgs/msg/Header.idl
  geometry_msgs/msg/Point.idl
  geometry_msgs/msg/Quaternion.idl
  geometry_msgs/msg/Pose.idl
  geometry_msgs/msg/PoseStamped.idl
)
add_library(lfc::msgs ALIAS lfc_msgs)
