# curbside::synth — synthetic PSI-format scenes with an exact Bayes posterior (docs/data.md).
add_library(curbside_synth
  scene_model.cpp
  description_text.cpp
  window_posterior.cpp
  synth_tree.cpp
  label_statistics.cpp
)
add_library(curbside::synth ALIAS curbside_synth)
curbside_project_target(curbside_synth)
target_link_libraries(curbside_synth PUBLIC curbside::model curbside::metrics curbside::data Eigen3::Eigen nlohmann_json::nlohmann_json)
# GCC 12 reports a false maybe-uninitialized inside its own avx512fintrin.h when Eigen's small
# Cholesky is compiled with -march=native; the warning is in the compiler's intrinsics header.
target_compile_options(curbside_synth PRIVATE -Wno-maybe-uninitialized)

add_executable(curbside-synth cli/synth_main.cpp)
curbside_project_target(curbside-synth)
target_link_libraries(curbside-synth PRIVATE curbside::synth curbside::metrics)
target_compile_definitions(curbside-synth PRIVATE CURBSIDE_SHARED_DIR="${CURBSIDE_SHARED_DIR}")
set_target_properties(curbside-synth PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

add_executable(curbside-synth-stats cli/synth_stats_main.cpp)
curbside_project_target(curbside-synth-stats)
target_link_libraries(curbside-synth-stats PRIVATE curbside::synth curbside::data)
set_target_properties(curbside-synth-stats PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME synth_unit_tests LABEL unit
    SOURCES scene_model_test.cpp window_posterior_test.cpp synth_tree_test.cpp label_statistics_test.cpp
    LIBS curbside::synth
    DEPENDS curbside-synth)
endif()
# The baseline and the end-to-end pieces need the PSI reader and the extractor (curbside::data).
add_library(curbside_synth_baseline logistic_baseline.cpp)
add_library(curbside::synth_baseline ALIAS curbside_synth_baseline)
curbside_project_target(curbside_synth_baseline)
target_link_libraries(curbside_synth_baseline PUBLIC curbside::data Eigen3::Eigen)
target_compile_options(curbside_synth_baseline PRIVATE -Wno-maybe-uninitialized)

add_executable(curbside-synth-bench cli/synth_bench_main.cpp)
curbside_project_target(curbside-synth-bench)
target_link_libraries(curbside-synth-bench PRIVATE curbside::synth curbside::synth_baseline curbside::data curbside::metrics)
target_compile_definitions(curbside-synth-bench PRIVATE CURBSIDE_SHARED_DIR="${CURBSIDE_SHARED_DIR}")
set_target_properties(curbside-synth-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME synth_reader_tests LABEL golden
    SOURCES synth_reader_test.cpp
    LIBS curbside::synth curbside::data)
  curbside_add_test(NAME synth_end_to_end_tests LABEL golden TIMEOUT 120
    SOURCES synth_end_to_end_test.cpp
    LIBS curbside::synth curbside::synth_baseline curbside::data)
endif()
