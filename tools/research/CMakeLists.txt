# curbside::research — analysis tools that are not part of the product: the synthetic generator's
# label statistics (docs/data.md); the logistic-regression reference they use is curbside::baselines.
# Nothing of the product links this library.
add_library(curbside_research label_statistics.cpp)
add_library(curbside::research ALIAS curbside_research)
curbside_project_target(curbside_research)
curbside_public_headers(curbside_research research)
target_link_libraries(curbside_research PUBLIC curbside::baselines curbside::data curbside::model Eigen3::Eigen
                                               PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(curbside_research PRIVATE ${CURBSIDE_NO_MAYBE_UNINITIALIZED})  # GCC 12 avx512 false positive under Eigen

foreach(tool synth-bench synth-stats)
  string(REPLACE "-" "_" source "${tool}_main.cpp")
  add_executable(curbside-${tool} ${source})
  curbside_project_target(curbside-${tool})
  target_link_libraries(curbside-${tool} PRIVATE curbside::research curbside::synth curbside::eval CLI11::CLI11)
  target_compile_definitions(curbside-${tool} PRIVATE CURBSIDE_SHARED_DIR="${CURBSIDE_SHARED_DIR}")
  set_target_properties(curbside-${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endforeach()

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME research_unit_tests LABEL unit
    SOURCES label_statistics_test.cpp
    LIBS curbside::research)
  curbside_add_test(NAME research_end_to_end_tests LABEL golden TIMEOUT 120
    SOURCES synth_end_to_end_test.cpp
    LIBS curbside::research curbside::synth curbside::eval)
endif()
