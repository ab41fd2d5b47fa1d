# lfc_idl_library(target IDL path/under/idl/Foo.idl ...)
#
# Runs fastddsgen (-typeros2, so DDS type names follow ROS 2: pkg::msg::dds_::Type_) on each IDL
# file at build time, into ${CMAKE_BINARY_DIR}/idl_gen/<same relative path>. Nothing generated is
# committed. fastddsgen also re-emits every included IDL next to the file it processes; only the
# file's own sources are compiled, so each type is defined once and included by path
# ("builtin_interfaces/msg/Time.h") from the generation root.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(LFC_IDL_ROOT ${PROJECT_SOURCE_DIR}/idl)
set(LFC_IDL_GEN ${CMAKE_BINARY_DIR}/idl_gen)

function(lfc_idl_library target)
  cmake_parse_arguments(I "" "" "IDL;DEPENDS" ${ARGN})
  file(GLOB_RECURSE all_idl CONFIGURE_DEPENDS ${LFC_IDL_ROOT}/*.idl)
  set(sources "")
  foreach(idl IN LISTS I_IDL)
    get_filename_component(rel_dir ${idl} DIRECTORY)
    get_filename_component(name ${idl} NAME_WE)
    set(out_dir ${LFC_IDL_GEN}/${rel_dir})
    # fastddsgen preprocesses into <temp dir>/<name>.idl, /tmp by default: two builds on one
    # machine (two worktrees, CI beside a developer) generating the same file at once read each
    # other's half-written copy and emit empty types. Each file gets a temp folder of its own.
    set(tmp_dir ${CMAKE_BINARY_DIR}/idl_tmp/${rel_dir}/${name})
    set(outputs ${out_dir}/${name}.cxx ${out_dir}/${name}.h
                ${out_dir}/${name}PubSubTypes.cxx ${out_dir}/${name}PubSubTypes.h)
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir} ${tmp_dir}
      COMMAND ${FASTDDSGEN} -replace -typeros2 -cs -t ${tmp_dir} -I ${LFC_IDL_ROOT} -d ${out_dir} ${LFC_IDL_ROOT}/${idl}
      DEPENDS ${LFC_IDL_ROOT}/${idl} ${all_idl}
      COMMENT "fastddsgen ${idl}"
      VERBATIM)
    list(APPEND sources ${out_dir}/${name}.cxx ${out_dir}/${name}PubSubTypes.cxx)
  endforeach()
  add_library(${target} ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${LFC_IDL_GEN})
  target_link_libraries(${target} PUBLIC fastrtps fastcdr ${I_DEPENDS})
  # Generated code is not held to the project's warning set.
  target_compile_options(${target} PRIVATE -w)
endfunction()
