# curbside::trainer — the LibTorch model (MODEL.md §2–§6), the §7 training recipe and
# `curbside-train`. Built only with CURBSIDE_BUILD_TRAINING (LibTorch appears nowhere else).
add_library(curbside_trainer
  intent_module.cpp
  training_data.cpp
  trainer.cpp
  input_augmentation.cpp
  weight_average.cpp
  epoch_selection.cpp
  seed_result.cpp
  toy_dataset.cpp
  bundle_export.cpp
  report.cpp
)
add_library(curbside::trainer ALIAS curbside_trainer)
curbside_project_target(curbside_trainer)
target_link_libraries(curbside_trainer PUBLIC curbside::model curbside::metrics ${TORCH_LIBRARIES}
                                        PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME trainer_unit_tests LABEL unit
    SOURCES intent_module_test.cpp trainer_test.cpp input_augmentation_test.cpp weight_average_test.cpp epoch_selection_test.cpp report_test.cpp
    LIBS curbside::trainer)
endif()

add_executable(curbside-train cli/train_main.cpp)
curbside_project_target(curbside-train)
target_link_libraries(curbside-train PRIVATE curbside::trainer curbside::data)
set_target_properties(curbside-train PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
