# curbside::trainer — the LibTorch model (MODEL.md §2–§6), the §7 training recipe and
# `curbside-train`. Built only with CURBSIDE_BUILD_TRAINING (LibTorch appears nowhere else).
add_library(curbside_trainer
  intent_module.cpp
  training_data.cpp
  trainer.cpp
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
    SOURCES intent_module_test.cpp trainer_test.cpp
    LIBS curbside::trainer)
endif()
