# lfc-topic and the code only the tools need: the type registry (any known type by name, as text
# or JSON, flattened for CSV). lfcd does not link it. The MCAP writer and reader (lfc::mcap) and
# the IDL text of every message (lfc::msg_idl) are shared with lfcd's onboard logger.
add_library(lfc_dds_tools
  type_registry.cpp
)
add_library(lfc::dds_tools ALIAS lfc_dds_tools)
target_include_directories(lfc_dds_tools PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_dds_tools PUBLIC lfc::dds lfc::msg_idl lfc::mcap)
lfc_target_warnings(lfc_dds_tools)

add_executable(lfc-topic main.cpp common.cpp list.cpp echo.cpp hz.cpp pub.cpp command.cpp record.cpp export.cpp discovery.cpp)
target_link_libraries(lfc-topic PRIVATE lfc::dds_tools)
lfc_target_warnings(lfc-topic)
