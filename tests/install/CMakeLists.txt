# What `cmake --install` and the Debian package put where, and that the installed programs run
# from there with nothing of the checkout (tests/install/check_install.sh, check_package.sh).
if(TARGET lfcd AND TARGET lfc-scenario)
  add_test(NAME install.tree
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/tree)
  set_tests_properties(install.tree PROPERTIES LABELS unit TIMEOUT 300 RUN_SERIAL TRUE)
  add_test(NAME install.deb
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_package.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deb)
  set_tests_properties(install.deb PROPERTIES LABELS unit TIMEOUT 600 RUN_SERIAL TRUE)
endif()
