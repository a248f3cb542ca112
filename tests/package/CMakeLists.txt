# The installed package: install, build clients/examples out of tree against it, run it; the .deb.
curbside_add_script_test(NAME package_out_of_tree_test TIMEOUT 300
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_test.sh" "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}"
          "${PROJECT_BINARY_DIR}/test-tmp/package")
curbside_add_script_test(NAME package_deb_test TIMEOUT 300
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_BINARY_DIR}/test-tmp/deb")
