# curbside::idl — C++ types generated from curbside.idl (and the ROS 2 mirror curbside_ros2.idl)
# by fastddsgen at build time. Outputs live in the build tree only (never committed); include them
# as "curbside/idl/curbside.h", "curbside/idl/curbsidePubSubTypes.h", "curbside/idl/curbside_ros2PubSubTypes.h".
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/gen/curbside/idl")
set(gen_sources "")
foreach(idl curbside curbside_ros2)
  set(idl_file "${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl")
  set(outputs
    "${gen_dir}/${idl}.cxx" "${gen_dir}/${idl}.h"
    "${gen_dir}/${idl}PubSubTypes.cxx" "${gen_dir}/${idl}PubSubTypes.h")
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_dir}"
    COMMAND ${FASTDDSGEN} -replace -d "${gen_dir}" "${idl_file}"
    DEPENDS "${idl_file}"
    COMMENT "fastddsgen ${idl}.idl"
    VERBATIM)
  list(APPEND gen_sources ${outputs})
endforeach()

add_library(curbside_idl ${gen_sources})
add_library(curbside::idl ALIAS curbside_idl)
target_include_directories(curbside_idl SYSTEM PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/gen>")
target_link_libraries(curbside_idl PUBLIC fastcdr fastrtps)
# Generated code is not ours: no -Werror, and its warnings are hidden from dependants (SYSTEM).
target_compile_options(curbside_idl PRIVATE -w)
