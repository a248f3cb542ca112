# Model command-line tools; executables go to ${PROJECT_BINARY_DIR}/bin.
function(curbside_model_tool name source)
  add_executable(${name} ${source})
  curbside_project_target(${name})
  target_link_libraries(${name} PRIVATE curbside::model ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endfunction()

curbside_model_tool(curbside-make-model-fixtures make_model_fixtures.cpp)
target_compile_options(curbside-make-model-fixtures PRIVATE -ffp-contract=off)  # arch-independent inputs
curbside_model_tool(curbside-model model_main.cpp)
# Reads feature datasets through data/ (defined after model/; resolved at generate time).
curbside_model_tool(curbside-infer infer_main.cpp curbside::data)

if(CURBSIDE_BUILD_TESTS)
  file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/test-tmp")
  curbside_add_test(NAME model_cli_tests LABEL unit
    SOURCES infer_cli_test.cpp
    LIBS curbside::model curbside::data
    DEPENDS curbside-infer)
  # CLI smoke tests on the golden fixture: exit codes and the rejected rows.
  set(_golden "${PROJECT_SOURCE_DIR}/tests/fixtures/model/golden")
  add_test(NAME model_cli.infer_golden
    COMMAND curbside-infer --model ${_golden}/bundle --input ${_golden}/inputs.csv
            --output ${PROJECT_BINARY_DIR}/test-tmp/infer_golden.csv --mu)
  set_tests_properties(model_cli.infer_golden PROPERTIES LABELS golden
    PASS_REGULAR_EXPRESSION "24 rows, 4 rejected")
  add_test(NAME model_cli.infer_missing_model
    COMMAND curbside-infer --model ${_golden}/nope --input ${_golden}/inputs.csv --output x.csv)
  set_tests_properties(model_cli.infer_missing_model PROPERTIES LABELS unit WILL_FAIL TRUE)
  add_test(NAME model_cli.inspect_tiny
    COMMAND curbside-model inspect ${PROJECT_SOURCE_DIR}/tests/fixtures/model/tiny)
  set_tests_properties(model_cli.inspect_tiny PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "dims         d=8 heads=2 layers=1 ff=32 d_z=4")
  add_test(NAME model_cli.inspect_corrupt
    COMMAND curbside-model inspect ${PROJECT_SOURCE_DIR}/tests/fixtures/model/corrupt_checksum)
  set_tests_properties(model_cli.inspect_corrupt PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "SHA-256 [0-9a-f]+ does not match")
endif()
