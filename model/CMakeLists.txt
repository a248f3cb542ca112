# curbside::model — the plain C++ core: status values, feature schema, bundle, Eigen engine, metrics.
# No DDS and no LibTorch in here (docs/architecture.md).
add_library(curbside_model
  status.cpp
  feature_schema.cpp
)
add_library(curbside::model ALIAS curbside_model)
curbside_project_target(curbside_model)
target_link_libraries(curbside_model PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME model_unit_tests LABEL unit
    SOURCES status_test.cpp feature_schema_test.cpp
    LIBS curbside::model)
endif()
add_subdirectory(metrics)
if(CURBSIDE_BUILD_TRAINING)
  add_subdirectory(trainer)
endif()
