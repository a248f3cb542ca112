# curbside::metrics — evaluation metrics, calibration, Ledoit–Wolf / Mahalanobis statistics,
# group-jackknife standard errors.
# Plain C++/Eigen (no LibTorch): used by the trainer, the report and any evaluation tool.
add_library(curbside_metrics
  classification.cpp
  calibration.cpp
  ledoit_wolf.cpp
  selective.cpp
  resampling.cpp
)
add_library(curbside::metrics ALIAS curbside_metrics)
curbside_project_target(curbside_metrics)
# GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (predux of
# _mm256_undefined_pd) with -march=native; it is in Eigen's headers, not in this code.
target_compile_options(curbside_metrics PRIVATE -Wno-maybe-uninitialized)
target_link_libraries(curbside_metrics PUBLIC curbside::model Eigen3::Eigen)

if(CURBSIDE_BUILD_TESTS)
  set(_metrics_tests classification_test.cpp calibration_test.cpp ledoit_wolf_test.cpp selective_test.cpp resampling_test.cpp)
  curbside_add_test(NAME metrics_unit_tests LABEL unit SOURCES ${_metrics_tests} LIBS curbside::metrics)
  set_source_files_properties(${_metrics_tests} PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
