# curbside::model — the feature schema, the bundle format and the allocation-free Eigen engine.
# No DDS, no dataset code and no LibTorch in here (docs/architecture.md).
set(CURBSIDE_MODEL_SOURCES
  feature_schema.cpp
  quantile_table.cpp
  model_config.cpp
  tensor_names.cpp
  bundle.cpp
  random_bundle.cpp
  aligned_buffer.cpp
  packed_linear.cpp
  gelu.cpp
  layer_norm.cpp
  multihead_attention.cpp
  highway_encoder.cpp
  transformer_layer.cpp
  classification_head.cpp
  uncertainty_head.cpp
  inference_types.cpp
  workspace.cpp
  model.cpp
  uncertainty_fit.cpp
  reference_forward.cpp
  sample_csv.cpp
)
# The fixture generator must give the same bytes for every CURBSIDE_ARCH: no FMA contraction.
set_source_files_properties(random_bundle.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
add_library(curbside_model ${CURBSIDE_MODEL_SOURCES})
add_library(curbside::model ALIAS curbside_model)
curbside_project_target(curbside_model)
curbside_public_headers(curbside_model model)
# GCC 12 raises a false -Wmaybe-uninitialized inside avx512fintrin.h (the _mm512_undefined_ps
# pass-through operand) whenever Eigen's AVX-512 exp/erf packet code is inlined.
target_compile_options(curbside_model PRIVATE ${CURBSIDE_NO_MAYBE_UNINITIALIZED})
target_link_libraries(curbside_model PUBLIC curbside::base Eigen3::Eigen nlohmann_json::nlohmann_json)

add_subdirectory(cli)

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME model_unit_tests LABEL unit
    SOURCES feature_schema_test.cpp tensor_names_test.cpp bundle_test.cpp quantile_table_test.cpp
            gelu_test.cpp packed_linear_test.cpp model_test.cpp input_range_test.cpp uncertainty_fit_test.cpp
    LIBS curbside::model)
  curbside_add_test(NAME model_golden_test LABEL golden
    SOURCES golden_test.cpp
    LIBS curbside::model)

  # The no-malloc test links its own copy of the engine built with EIGEN_RUNTIME_NO_MALLOC and
  # assertions on (Eigen's guard is an eigen_assert, compiled out under NDEBUG). It replaces
  # malloc/operator new, which a sanitizer runtime also does: skipped under CURBSIDE_SANITIZE.
  if(NOT CURBSIDE_SANITIZE)
    add_library(curbside_model_checked STATIC ${CURBSIDE_MODEL_SOURCES})
    curbside_project_target(curbside_model_checked)
    curbside_public_headers(curbside_model_checked model)
    target_compile_options(curbside_model_checked PRIVATE ${CURBSIDE_NO_MAYBE_UNINITIALIZED} PUBLIC -UNDEBUG)
    target_compile_definitions(curbside_model_checked PUBLIC EIGEN_RUNTIME_NO_MALLOC)
    target_link_libraries(curbside_model_checked PUBLIC curbside::base Eigen3::Eigen nlohmann_json::nlohmann_json)
    curbside_add_test(NAME model_no_malloc_test LABEL unit
      SOURCES no_malloc_test.cpp
      LIBS curbside_model_checked curbside::malloc_counter)
  endif()
endif()

