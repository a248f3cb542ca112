# Tools above the product libraries: each links the layers it spans. research/ holds the
# analysis tools that are not part of the product (no library of the product links them).
add_executable(curbside-infer infer_main.cpp)   # a bundle (model) over a feature dataset (data)
curbside_project_target(curbside-infer)
target_link_libraries(curbside-infer PRIVATE curbside::model curbside::data CLI11::CLI11)
set_target_properties(curbside-infer PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TESTS)
  file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/test-tmp")
  curbside_add_test(NAME infer_cli_tests LABEL golden
    SOURCES infer_cli_test.cpp
    LIBS curbside::model curbside::data
    DEPENDS curbside-infer)
  set(_golden "${PROJECT_SOURCE_DIR}/tests/fixtures/model/golden")
  curbside_add_cli_test(NAME infer_cli.golden LABEL golden EXIT 0 MATCH "24 rows, 4 rejected"
    COMMAND $<TARGET_FILE:curbside-infer> --model ${_golden}/bundle --input ${_golden}/inputs.csv
            --output ${PROJECT_BINARY_DIR}/test-tmp/infer_golden.csv --mu)
  curbside_add_cli_test(NAME infer_cli.missing_model LABEL unit EXIT 1 MATCH "golden/nope"
    COMMAND $<TARGET_FILE:curbside-infer> --model ${_golden}/nope --input ${_golden}/inputs.csv
            --output ${PROJECT_BINARY_DIR}/test-tmp/never_written.csv)
endif()

# Not product code: the sanitizer trees leave the research tools out. They use the reference
# learners of baselines/, which come with the trainer.
if(NOT CURBSIDE_SANITIZE AND CURBSIDE_BUILD_TRAINING)
  add_subdirectory(research)
endif()
