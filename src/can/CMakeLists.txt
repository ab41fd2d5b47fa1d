# lfc_dronecan: the pure DroneCAN (UAVCAN v0) protocol codec, no I/O.
add_library(lfc_dronecan
  dronecan/bits.cpp
  dronecan/candump.cpp
  dronecan/dsdl_signature.cpp
  dronecan/frames.cpp
  dronecan/messages.cpp
  dronecan/trackers.cpp
  dronecan/transfer.cpp
)
add_library(lfc::dronecan ALIAS lfc_dronecan)
target_include_directories(lfc_dronecan PUBLIC ${PROJECT_SOURCE_DIR}/include)
lfc_target_warnings(lfc_dronecan)

# lfc_can: the SocketCAN driver and the DroneCAN node helper built on it.
add_library(lfc_can
  node.cpp
  socketcan.cpp
)
add_library(lfc::can ALIAS lfc_can)
target_include_directories(lfc_can PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_can PUBLIC lfc::dronecan)
lfc_target_warnings(lfc_can)

# lfc-can: encode / decode / dump DroneCAN traffic (docs/dronecan.md).
add_executable(lfc-can tool/lfc_can.cpp)
target_link_libraries(lfc-can PRIVATE lfc::can lfc::common)
lfc_target_warnings(lfc-can)
