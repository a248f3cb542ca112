# What `cmake --install` and the .deb (CPack) put where, and the exported CMake package
# (find_package(Curbside), cmake/CurbsideConfig.cmake.in). Included last by the top-level
# CMakeLists.txt, once every target exists. docs/building.md, "Installing".
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CURBSIDE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/Curbside")
set(CURBSIDE_INSTALL_PROFILES "${CMAKE_INSTALL_DATADIR}/curbside/profiles")
set(CURBSIDE_INSTALL_MODEL "${CMAKE_INSTALL_DATADIR}/curbside/model")
# The bundle for vehicles without human annotators (docs/model.md, "Perception-only bundle").
set(CURBSIDE_INSTALL_PERCEPTION_MODEL "${CMAKE_INSTALL_DATADIR}/curbside/model-perception-only")

# Programs a user runs; the research tools and test helpers are not installed.
set(_programs curbsided curbside-dds-probe curbside-replay curbside-planner curbside-load
    curbside-demo-bundle curbside-model curbside-infer curbside-data curbside-eval-psi curbside-synth)
foreach(optional curbside-viz curbside-train curbside-baselines)
  if(TARGET ${optional})
    list(APPEND _programs ${optional})
  endif()
endforeach()
install(TARGETS ${_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# The libraries an integrator links, as curbside::<name> (the same names as inside the tree).
set(_exported curbside_base curbside_model curbside_data curbside_idl curbside_dds curbside_client)
foreach(tgt ${_exported})
  string(REPLACE "curbside_" "" name "${tgt}")
  set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${name})
endforeach()
install(TARGETS ${_exported} EXPORT CurbsideTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT CurbsideTargets NAMESPACE curbside:: DESTINATION ${CURBSIDE_INSTALL_CMAKEDIR}
        COMPONENT development)
configure_package_config_file(cmake/CurbsideConfig.cmake.in
  "${PROJECT_BINARY_DIR}/CurbsideConfig.cmake"
  INSTALL_DESTINATION ${CURBSIDE_INSTALL_CMAKEDIR}
  PATH_VARS CURBSIDE_INSTALL_PROFILES CURBSIDE_INSTALL_MODEL CURBSIDE_INSTALL_PERCEPTION_MODEL)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/CurbsideConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/CurbsideConfig.cmake" "${PROJECT_BINARY_DIR}/CurbsideConfigVersion.cmake"
        DESTINATION ${CURBSIDE_INSTALL_CMAKEDIR} COMPONENT development)

# Headers of the exported layers, as <prefix>/include/curbside/<layer>/ (tests and tools excluded).
foreach(layer base model data dds clients)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/${layer}/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/curbside/${layer}"
          COMPONENT development FILES_MATCHING PATTERN "*.hpp"
          PATTERN "*_test*" EXCLUDE PATTERN "cli" EXCLUDE PATTERN "examples" EXCLUDE
          PATTERN "window_figure.hpp" EXCLUDE)
endforeach()
install(DIRECTORY "${PROJECT_BINARY_DIR}/idl/gen/curbside/idl/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/curbside/idl"
        COMPONENT development FILES_MATCHING PATTERN "*.h")
install(FILES idl/curbside.idl idl/curbside_ros2.idl DESTINATION "${CMAKE_INSTALL_DATADIR}/curbside/idl"
        COMPONENT runtime)

# Data: the DDS profiles, the two shipped bundles, the deployment files and the user docs.
install(DIRECTORY deploy/profiles/ DESTINATION ${CURBSIDE_INSTALL_PROFILES} COMPONENT runtime
        FILES_MATCHING PATTERN "*.xml")
install(FILES model/default/model.json model/default/model.safetensors model/default/policy.json
              DESTINATION ${CURBSIDE_INSTALL_MODEL}
        COMPONENT runtime)
install(DIRECTORY model/default/report DESTINATION ${CURBSIDE_INSTALL_MODEL} COMPONENT runtime)
install(FILES model/perception-only/model.json model/perception-only/model.safetensors
        DESTINATION ${CURBSIDE_INSTALL_PERCEPTION_MODEL} COMPONENT runtime)
install(DIRECTORY model/perception-only/report DESTINATION ${CURBSIDE_INSTALL_PERCEPTION_MODEL} COMPONENT runtime)
install(FILES deploy/curbsided.example.json DESTINATION "${CMAKE_INSTALL_DATADIR}/curbside" COMPONENT runtime)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime
        FILES_MATCHING PATTERN "*.md" PATTERN "notes" EXCLUDE)
# The unit and the host config carry absolute paths: rewritten for this installation's prefix.
foreach(pair "deploy/systemd/curbsided.service|lib/systemd/system/curbsided.service"
             "deploy/curbsided.host.json|@SYSCONFDIR@/curbside/curbsided.json")
  string(REPLACE "|" ";" pair "${pair}")
  list(GET pair 0 source)
  list(GET pair 1 target)
  install(CODE "set(SOURCE \"${PROJECT_SOURCE_DIR}/${source}\")
set(TARGET \"${target}\")
include(\"${PROJECT_SOURCE_DIR}/cmake/InstallConfigured.cmake\")" COMPONENT runtime)
endforeach()

# The .deb: `cpack --config build/CPackConfig.cmake` (./curbside package). Its prefix is the
# install prefix (configure with -DCMAKE_INSTALL_PREFIX=/usr for a Debian-policy package).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME curbside)
set(CPACK_PACKAGE_VENDOR "Curbside")
set(CPACK_PACKAGE_CONTACT "Curbside maintainers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Pedestrian crossing-intent prediction served over DDS")
set(CPACK_PACKAGING_INSTALL_PREFIX "${CMAKE_INSTALL_PREFIX}")
set(CPACK_SET_DESTDIR ON)   # install(CODE) above writes through DESTDIR
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)   # runtime dependencies from the binaries (dpkg-shlibdeps)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev, nlohmann-json3-dev, libfastrtps-dev, libssl-dev")  # for find_package(Curbside)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
