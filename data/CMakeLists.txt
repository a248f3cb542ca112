# curbside::data — PSI reader, official evaluation, feature streams, synthetic scenes (issue 3).
add_library(curbside_data
  description_cues.cpp feature_extraction.cpp feature_extractor.cpp feature_table.cpp text_embedding.cpp
  dataset_report.cpp
  feature_dataset.cpp
  json_file.cpp
  perception_only.cpp
  prediction_json.cpp
  progress_bar.cpp
  psi_eval.cpp
  psi_extension.cpp
  psi_reader.cpp
  psi_sample.cpp
  psi_segments.cpp
  observed_rate.cpp
  streaming_extractor.cpp
  synthetic_truth.cpp
)
add_library(curbside::data ALIAS curbside_data)
curbside_project_target(curbside_data)
curbside_public_headers(curbside_data data)
target_link_libraries(curbside_data PUBLIC curbside::model curbside::base nlohmann_json::nlohmann_json Threads::Threads)

add_executable(curbside-eval-psi cli/eval_psi_main.cpp)
curbside_project_target(curbside-eval-psi)
target_link_libraries(curbside-eval-psi PRIVATE curbside::data CLI11::CLI11)
set_target_properties(curbside-eval-psi PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

add_executable(curbside-data cli/data_main.cpp)
curbside_project_target(curbside-data)
target_link_libraries(curbside-data PRIVATE curbside::data CLI11::CLI11)
set_target_properties(curbside-data PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME data_psi_unit_tests LABEL unit
    SOURCES dataset_report_test.cpp feature_dataset_test.cpp psi_sample_test.cpp psi_eval_test.cpp psi_extension_test.cpp psi_reader_test.cpp psi_segments_test.cpp
            synthetic_truth_test.cpp
    LIBS curbside::data)
  curbside_add_test(NAME data_psi_golden_tests LABEL golden
    SOURCES data_cli_golden_test.cpp psi_eval_golden_test.cpp psi_reader_golden_test.cpp
    LIBS curbside::data
    DEPENDS curbside-eval-psi curbside-data curbside-synth)
endif()
set_source_files_properties(text_embedding.cpp text_embedding_test.cpp PROPERTIES COMPILE_OPTIONS ${CURBSIDE_NO_MAYBE_UNINITIALIZED})  # GCC 12 avx512 intrinsics false positive under Eigen
if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME data_feature_unit_tests LABEL unit SOURCES description_cues_test.cpp feature_table_test.cpp feature_extractor_test.cpp perception_only_test.cpp text_embedding_test.cpp LIBS curbside::data)
endif()
if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME data_streaming_unit_tests LABEL unit SOURCES streaming_extractor_test.cpp LIBS curbside::data)
  # The allocation counter replaces malloc, as a sanitizer runtime does: skipped under CURBSIDE_SANITIZE.
  if(NOT CURBSIDE_SANITIZE)
    curbside_add_test(NAME data_streaming_no_malloc_test LABEL unit
      SOURCES streaming_extractor_no_malloc_test.cpp
      LIBS curbside::data curbside::malloc_counter)
  endif()
endif()
