# curbside::baselines — the reference learners the intent model is compared with (L2 logistic
# regression; gradient-boosted trees through XGBoost's C API), their grouping and bootstrap
# intervals over videos, and `curbside-baselines`. Above data/ and eval/, below train/, which
# links it for its report.
add_library(curbside_baselines
  design_matrix.cpp
  standardizer.cpp
  logistic_regression.cpp
  boosted_trees.cpp
  window_groups.cpp
  video_bootstrap.cpp
  group_scores.cpp
  reference_learners.cpp
  holdout.cpp
  model_predictions.cpp
)
add_library(curbside::baselines ALIAS curbside_baselines)
curbside_project_target(curbside_baselines)
curbside_public_headers(curbside_baselines baselines)
target_compile_options(curbside_baselines PRIVATE ${CURBSIDE_NO_MAYBE_UNINITIALIZED})  # GCC 12 avx512 false positive under Eigen
target_link_libraries(curbside_baselines PUBLIC curbside::data curbside::eval curbside::model Eigen3::Eigen
                                                nlohmann_json::nlohmann_json
                                         PRIVATE Curbside::XGBoost)

add_executable(curbside-baselines cli/baselines_main.cpp)
curbside_project_target(curbside-baselines)
target_link_libraries(curbside-baselines PRIVATE curbside::baselines curbside::data CLI11::CLI11)
set_target_properties(curbside-baselines PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TESTS)
  set(_baselines_tests logistic_regression_test.cpp boosted_trees_test.cpp video_bootstrap_test.cpp
                       window_groups_test.cpp holdout_test.cpp baselines_cli_test.cpp
                       model_predictions_test.cpp)
  curbside_add_test(NAME baselines_unit_tests LABEL unit
    SOURCES ${_baselines_tests}
    LIBS curbside::baselines
    DEPENDS curbside-baselines)
  set_source_files_properties(${_baselines_tests} PROPERTIES COMPILE_OPTIONS ${CURBSIDE_NO_MAYBE_UNINITIALIZED})
  file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/test-tmp")
  curbside_add_cli_test(NAME baselines_cli.bad_argument LABEL unit EXIT 2 MATCH "--replicates"
    COMMAND $<TARGET_FILE:curbside-baselines> --data ${PROJECT_BINARY_DIR}/test-tmp --replicates -3)
  curbside_add_cli_test(NAME baselines_cli.missing_data LABEL unit EXIT 2 MATCH "--data is required"
    COMMAND $<TARGET_FILE:curbside-baselines>)
  curbside_add_cli_test(NAME baselines_cli.missing_file LABEL unit EXIT 1 MATCH "no_such_features"
    COMMAND $<TARGET_FILE:curbside-baselines> --data ${PROJECT_BINARY_DIR}/test-tmp/no_such_features)
endif()
