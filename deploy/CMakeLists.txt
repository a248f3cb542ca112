# deploy/ holds DDS XML profiles and deployment files; nothing to compile. Its tests check that
# every profile parses (and the loopback policy's verdict on each) and the systemd unit.
if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME deploy_unit_tests LABEL unit
    SOURCES deploy_profiles_test.cpp
    LIBS curbside::dds curbside::service)
  add_test(NAME deploy_systemd_verify
    COMMAND ${CMAKE_COMMAND} -DUNIT=${CMAKE_CURRENT_SOURCE_DIR}/systemd/curbsided.service
            -DCURBSIDED=$<TARGET_FILE:curbsided> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/systemd_verify
            -P ${CMAKE_CURRENT_SOURCE_DIR}/systemd/verify_unit.cmake)
  set_tests_properties(deploy_systemd_verify PROPERTIES LABELS unit TIMEOUT 60)
endif()
