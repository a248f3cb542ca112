# curbside::synth — synthetic PSI-format scenes with an exact Bayes posterior (docs/data.md).
add_library(curbside_synth
  scene_model.cpp
  description_text.cpp
  window_posterior.cpp
  synth_tree.cpp
)
add_library(curbside::synth ALIAS curbside_synth)
curbside_project_target(curbside_synth)
curbside_public_headers(curbside_synth synth)
target_link_libraries(curbside_synth PUBLIC curbside::data curbside::eval curbside::model Eigen3::Eigen
                                            nlohmann_json::nlohmann_json)
# GCC 12 reports a false maybe-uninitialized inside its own avx512fintrin.h when Eigen's small
# Cholesky is compiled with -march=native; the warning is in the compiler's intrinsics header.
target_compile_options(curbside_synth PRIVATE ${CURBSIDE_NO_MAYBE_UNINITIALIZED})

add_executable(curbside-synth cli/synth_main.cpp)
curbside_project_target(curbside-synth)
target_link_libraries(curbside-synth PRIVATE curbside::synth curbside::eval CLI11::CLI11)
target_compile_definitions(curbside-synth PRIVATE CURBSIDE_SHARED_DIR="${CURBSIDE_SHARED_DIR}")
set_target_properties(curbside-synth PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME synth_unit_tests LABEL unit
    SOURCES scene_model_test.cpp window_posterior_test.cpp synth_tree_test.cpp
    LIBS curbside::synth
    DEPENDS curbside-synth)
  curbside_add_test(NAME synth_reader_tests LABEL golden
    SOURCES synth_reader_test.cpp
    LIBS curbside::synth curbside::data)
endif()
