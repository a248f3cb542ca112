# Model command-line tools; executables go to ${PROJECT_BINARY_DIR}/bin.
function(curbside_model_tool name source)
  add_executable(${name} ${source})
  curbside_project_target(${name})
  target_link_libraries(${name} PRIVATE curbside::model CLI11::CLI11 ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endfunction()

curbside_model_tool(curbside-make-model-fixtures make_model_fixtures.cpp)
target_compile_options(curbside-make-model-fixtures PRIVATE -ffp-contract=off)  # arch-independent inputs
# fit-uncertainty reads a feature dataset (data/): the tool spans the layers it reads.
curbside_model_tool(curbside-model model_main.cpp curbside::data)

if(CURBSIDE_BUILD_TESTS)
  add_test(NAME model_cli.inspect_tiny
    COMMAND curbside-model inspect ${PROJECT_SOURCE_DIR}/tests/fixtures/model/tiny)
  set_tests_properties(model_cli.inspect_tiny PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "dims         d=8 heads=2 layers=1 ff=32 d_z=4")
  add_test(NAME model_cli.inspect_corrupt
    COMMAND curbside-model inspect ${PROJECT_SOURCE_DIR}/tests/fixtures/model/corrupt_checksum)
  set_tests_properties(model_cli.inspect_corrupt PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "SHA-256 [0-9a-f]+ does not match")
endif()

if(CURBSIDE_BUILD_TESTS)
  set(_tiny "${PROJECT_SOURCE_DIR}/tests/fixtures/model/tiny")
  curbside_add_cli_test(NAME model_cli.inspect_tiny_uncertainty LABEL unit EXIT 0
    MATCH "uncertainty  split=synthetic n=1000 knots=101 ambiguity_margin=0.02 decided_coverage=0.9"
    COMMAND $<TARGET_FILE:curbside-model> inspect ${_tiny})
  # Refused before anything is written (the fixture is never modified): a dataset that is not there.
  curbside_add_cli_test(NAME model_cli.fit_uncertainty_missing_dataset LABEL unit EXIT 1 MATCH "no_such_features"
    COMMAND $<TARGET_FILE:curbside-model> fit-uncertainty ${_tiny} --features ${PROJECT_BINARY_DIR}/no_such_features)
  curbside_add_cli_test(NAME model_cli.fit_uncertainty_needs_features LABEL unit EXIT 2 MATCH "--features"
    COMMAND $<TARGET_FILE:curbside-model> fit-uncertainty ${_tiny})
endif()
