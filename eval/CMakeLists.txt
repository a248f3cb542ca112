# curbside::eval — evaluation metrics, calibration, Ledoit–Wolf / Mahalanobis statistics,
# group-jackknife standard errors.
# Plain C++/Eigen (no LibTorch): used by the trainer, the report and any evaluation tool.
add_library(curbside_eval
  classification.cpp
  calibration.cpp
  ledoit_wolf.cpp
  selective.cpp
  resampling.cpp
  group_bootstrap.cpp
)
add_library(curbside::eval ALIAS curbside_eval)
curbside_project_target(curbside_eval)
# GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (predux of
# _mm256_undefined_pd) with -march=native; it is in Eigen's headers, not in this code.
target_compile_options(curbside_eval PRIVATE ${CURBSIDE_NO_MAYBE_UNINITIALIZED})
curbside_public_headers(curbside_eval eval)
target_link_libraries(curbside_eval PUBLIC curbside::base Eigen3::Eigen)

if(CURBSIDE_BUILD_TESTS)
  set(_eval_tests classification_test.cpp calibration_test.cpp ledoit_wolf_test.cpp selective_test.cpp resampling_test.cpp
                group_bootstrap_test.cpp)
  curbside_add_test(NAME eval_unit_tests LABEL unit SOURCES ${_eval_tests} LIBS curbside::eval)
  set_source_files_properties(${_eval_tests} PROPERTIES COMPILE_OPTIONS ${CURBSIDE_NO_MAYBE_UNINITIALIZED})
endif()
