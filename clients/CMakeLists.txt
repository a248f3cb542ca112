# curbside::client — client library, replay, planner, load generator, visualiser (issue 7).
# The library is the typed DDS edge every client uses; the tools in cli/ are thin shells over it.
add_library(curbside_client
  answer_tally.cpp
  client_participant.cpp
  feature_publisher.cpp
  feature_sampler.cpp
  frame_builder.cpp
  frame_validation.cpp
  load_step.cpp
  observation_publisher.cpp
  planner_policy.cpp
  reader_match.cpp
  replay_plan.cpp
  walking_pedestrians.cpp
)
add_library(curbside::client ALIAS curbside_client)
curbside_project_target(curbside_client)
curbside_public_headers(curbside_client clients)
target_link_libraries(curbside_client PUBLIC curbside::dds curbside::data curbside::model curbside::idl Threads::Threads)

function(curbside_client_tool name source)
  add_executable(${name} ${source})
  curbside_project_target(${name})
  target_link_libraries(${name} PRIVATE curbside::client CLI11::CLI11 ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endfunction()

curbside_client_tool(curbside-replay cli/replay_main.cpp)
curbside_client_tool(curbside-planner cli/planner_main.cpp)
curbside_client_tool(curbside-load cli/load_main.cpp)
curbside_client_tool(curbside-demo-bundle cli/demo_bundle_main.cpp)
if(CURBSIDE_BUILD_VIZ)
  add_library(curbside_window_figure window_figure.cpp)
  curbside_project_target(curbside_window_figure)
  curbside_public_headers(curbside_window_figure clients)
  target_link_libraries(curbside_window_figure PUBLIC curbside::data curbside::model opencv_core opencv_imgproc)
  curbside_client_tool(curbside-viz cli/viz_main.cpp curbside_window_figure opencv_imgcodecs opencv_videoio)
endif()

# The examples of docs/clients.md (included there verbatim): built in CI so they stay true.
curbside_client_tool(curbside-example-publish-and-listen examples/publish_and_listen.cpp)
curbside_client_tool(curbside-example-live-observations examples/live_observations.cpp)

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME client_unit_tests LABEL unit
    SOURCES planner_policy_test.cpp frame_validation_test.cpp frame_builder_test.cpp
            latency_stats_test.cpp answer_tally_test.cpp load_step_test.cpp reader_match_test.cpp
            observation_publisher_test.cpp walking_pedestrians_test.cpp
    LIBS curbside::client curbside::synth)
endif()
