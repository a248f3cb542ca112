# curbside::idl — C++ types generated from curbside.idl by fastddsgen at build time.
# Outputs live in the build tree only (never committed); include them as "idl/curbside.h" and
# "idl/curbsidePubSubTypes.h".
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/gen/idl")
set(idl_file "${CMAKE_CURRENT_SOURCE_DIR}/curbside.idl")
set(gen_sources
  "${gen_dir}/curbside.cxx" "${gen_dir}/curbside.h"
  "${gen_dir}/curbsidePubSubTypes.cxx" "${gen_dir}/curbsidePubSubTypes.h")

add_custom_command(
  OUTPUT ${gen_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_dir}"
  COMMAND ${FASTDDSGEN} -replace -d "${gen_dir}" "${idl_file}"
  DEPENDS "${idl_file}"
  COMMENT "fastddsgen curbside.idl"
  VERBATIM)

add_library(curbside_idl ${gen_sources})
add_library(curbside::idl ALIAS curbside_idl)
target_include_directories(curbside_idl SYSTEM PUBLIC "${CMAKE_CURRENT_BINARY_DIR}/gen")
target_link_libraries(curbside_idl PUBLIC fastcdr fastrtps)
# Generated code is not ours: no -Werror, and its warnings are hidden from dependants (SYSTEM).
target_compile_options(curbside_idl PRIVATE -w)
