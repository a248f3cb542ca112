# curbside::train — the LibTorch model (MODEL.md §2–§6), the §7 training recipe and
# `curbside-train`; its report compares the model with curbside::baselines. Built only with
# CURBSIDE_BUILD_TRAINING (LibTorch appears nowhere else).
add_library(curbside_train
  intent_module.cpp
  training_data.cpp
  trainer.cpp
  checkpoint.cpp
  input_noise.cpp
  epoch_selection.cpp
  seed_result.cpp
  toy_dataset.cpp
  bundle_export.cpp
  report.cpp
  report_comparison.cpp
  report_figures.cpp
)
add_library(curbside::train ALIAS curbside_train)
curbside_project_target(curbside_train)
curbside_public_headers(curbside_train train)
target_link_libraries(curbside_train PUBLIC curbside::baselines curbside::data curbside::eval curbside::model ${TORCH_LIBRARIES}
                                        PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME trainer_unit_tests LABEL unit
    SOURCES intent_module_test.cpp trainer_test.cpp input_noise_test.cpp epoch_selection_test.cpp report_test.cpp
    LIBS curbside::train)
endif()

add_executable(curbside-train cli/train_main.cpp)
curbside_project_target(curbside-train)
target_link_libraries(curbside-train PRIVATE curbside::train curbside::baselines curbside::data CLI11::CLI11)
set_target_properties(curbside-train PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TESTS)
  curbside_add_cli_test(NAME train_cli.holdout_needs_data LABEL unit EXIT 2 MATCH "--holdout: needs --data"
    COMMAND $<TARGET_FILE:curbside-train> --toy 100 --out ${PROJECT_BINARY_DIR}/test-tmp/never_trained --holdout features)
  curbside_add_cli_test(NAME train_cli.holdout_empty LABEL unit EXIT 2 MATCH "--holdout: expected a feature dataset"
    COMMAND $<TARGET_FILE:curbside-train> --data features --out ${PROJECT_BINARY_DIR}/test-tmp/never_trained --holdout " ")
endif()
