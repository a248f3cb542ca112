# curbside::dds — the DDS edge shared by the service and the clients: RAII handles for
# participants, writers and readers, XML profile loading, and the loopback policy guard.
add_library(curbside_dds
  cdr_prescan.cpp
  dds_environment.cpp
  guarded_types.cpp
  instance_slots.cpp
  loopback_policy.cpp
  participant.cpp
  probe_frames.cpp
  profile_loader.cpp
  security_settings.cpp
)
add_library(curbside::dds ALIAS curbside_dds)
curbside_project_target(curbside_dds)
curbside_public_headers(curbside_dds dds)
target_link_libraries(curbside_dds PUBLIC curbside::idl curbside::base fastrtps)

add_executable(curbside-dds-probe cli/probe_main.cpp)
curbside_project_target(curbside-dds-probe)
target_link_libraries(curbside-dds-probe PRIVATE curbside::dds CLI11::CLI11)
set_target_properties(curbside-dds-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME dds_unit_tests LABEL unit
    SOURCES guarded_types_test.cpp guarded_observation_test.cpp idl_bounds_test.cpp instance_slots_test.cpp loopback_policy_test.cpp probe_frames_test.cpp security_settings_test.cpp
    LIBS curbside::dds)
endif()
