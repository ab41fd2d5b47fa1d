# lfc::command: the command gate, pure (no DDS, no clock of its own): the command values, the
# validator (kinds, numbers, limits) and the replay guard. The DDS adapter
# (lfc::dds::CommandSubscriber) runs every received command through it.
add_library(lfc_command
  command.cpp
  validator.cpp
  replay_guard.cpp
)
add_library(lfc::command ALIAS lfc_command)
target_include_directories(lfc_command PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_command PUBLIC lfc::common)
lfc_target_warnings(lfc_command)
