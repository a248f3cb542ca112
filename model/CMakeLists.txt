# curbside::model — the plain C++ core: status values, feature schema, bundle, Eigen engine, metrics.
# No DDS and no LibTorch in here (docs/architecture.md).
add_library(curbside_model
  status.cpp
  feature_schema.cpp
  model_config.cpp
  tensor_names.cpp
  safetensors.cpp
  sha256.cpp
  bundle.cpp
  random_bundle.cpp
)
add_library(curbside::model ALIAS curbside_model)
curbside_project_target(curbside_model)
target_link_libraries(curbside_model PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)

add_subdirectory(cli)

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME model_unit_tests LABEL unit
    SOURCES status_test.cpp feature_schema_test.cpp tensor_names_test.cpp safetensors_test.cpp bundle_test.cpp
    LIBS curbside::model)
endif()

# Other components of model/ (metrics, trainer) add their subdirectories below.
add_subdirectory(metrics)
if(CURBSIDE_BUILD_TRAINING)
  add_subdirectory(trainer)
endif()
