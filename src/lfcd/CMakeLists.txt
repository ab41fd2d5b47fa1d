# lfcd: the companion-computer daemon. lfc_lfcd_core holds what does not need the I/O components
# (configuration schema, systemd notification); the executable is the composition root.
add_library(lfc_lfcd_core
  config.cpp
  sd_notify.cpp
)
add_library(lfc::lfcd_core ALIAS lfc_lfcd_core)
target_include_directories(lfc_lfcd_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lfc_lfcd_core PUBLIC lfc::common lfc::flight)
lfc_target_warnings(lfc_lfcd_core)
