# curbside::service — curbsided, the Fast DDS inference service (issue 6). The library holds the
# worker pool, queues, translation and DDS shell; the binary only parses config and waits for signals.
add_library(curbside_service
  dispatcher.cpp
  frame_translation.cpp
  help_board.cpp
  intake_checks.cpp
  latency_histogram.cpp
  metrics_endpoint.cpp
  metrics_text.cpp
  model_registry.cpp
  perception_routing.cpp
  observation_translation.cpp
  service.cpp
  service_config.cpp
  vehicle_table.cpp
  worker.cpp
)
add_library(curbside::service ALIAS curbside_service)
curbside_project_target(curbside_service)
curbside_public_headers(curbside_service service)
target_link_libraries(curbside_service PUBLIC curbside::dds curbside::data curbside::model curbside::idl Threads::Threads
                      PRIVATE CLI11::CLI11 PkgConfig::HTTPLIB)

add_executable(curbsided cli/curbsided_main.cpp)
curbside_project_target(curbsided)
target_link_libraries(curbsided PRIVATE curbside::service)
set_target_properties(curbsided PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME service_unit_tests LABEL unit
    SOURCES service_config_test.cpp frame_translation_test.cpp observation_translation_test.cpp intake_checks_test.cpp latency_histogram_test.cpp spsc_ring_test.cpp
            vehicle_table_test.cpp worker_test.cpp help_board_test.cpp dispatcher_test.cpp perception_routing_test.cpp
            metrics_text_test.cpp metrics_endpoint_test.cpp
    LIBS curbside::service PkgConfig::HTTPLIB)
endif()

# The allocation counter replaces malloc/operator new, which a sanitizer runtime also does.
if(CURBSIDE_BUILD_TESTS AND NOT CURBSIDE_SANITIZE)
  curbside_add_test(NAME service_no_malloc_test LABEL unit SOURCES no_malloc_test.cpp LIBS curbside::service curbside::malloc_counter)
endif()
