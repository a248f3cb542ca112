# curbside::data — PSI reader, official evaluation, feature streams, synthetic scenes (issue 3).
add_library(curbside_data
  psi_sample.cpp
)
add_library(curbside::data ALIAS curbside_data)
curbside_project_target(curbside_data)
target_link_libraries(curbside_data PUBLIC curbside::model nlohmann_json::nlohmann_json)

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME data_psi_unit_tests LABEL unit
    SOURCES psi_sample_test.cpp
    LIBS curbside::data)
endif()
