# curbside::base — what every layer may use: Status/Result, SHA-256, the safetensors format, CPU
# affinity and thread names.
# Nothing here knows about models, datasets or DDS (docs/architecture.md).
add_library(curbside_base
  status.cpp
  sha256.cpp
  safetensors.cpp
  cpu_affinity.cpp
  thread_name.cpp
)
add_library(curbside::base ALIAS curbside_base)
curbside_project_target(curbside_base)
curbside_public_headers(curbside_base base)
target_link_libraries(curbside_base PRIVATE nlohmann_json::nlohmann_json OpenSSL::Crypto)

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME base_unit_tests LABEL unit
    SOURCES status_test.cpp safetensors_test.cpp cpu_affinity_test.cpp thread_name_test.cpp
    LIBS curbside::base nlohmann_json::nlohmann_json)
endif()
