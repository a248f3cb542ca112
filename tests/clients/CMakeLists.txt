# The clients against a real curbsided over loopback (each program spawns the processes it needs).
set(clients_tools curbsided curbside-replay curbside-planner curbside-load curbside-demo-bundle curbside-synth curbside-infer
    curbside-example-publish-and-listen curbside-example-live-observations)
curbside_add_dds_test(NAME clients_pipeline_test SOURCES clients_pipeline_test.cpp LIBS curbside::client TIMEOUT 120)
add_dependencies(clients_pipeline_test ${clients_tools})
curbside_add_dds_test(NAME clients_fallback_test SOURCES clients_fallback_test.cpp LIBS curbside::client TIMEOUT 120)
add_dependencies(clients_fallback_test ${clients_tools})
curbside_add_dds_test(NAME clients_load_test SOURCES clients_load_test.cpp LIBS curbside::client TIMEOUT 120)
add_dependencies(clients_load_test ${clients_tools})
if(CURBSIDE_BUILD_VIZ)
  curbside_add_dds_test(NAME clients_viz_test SOURCES clients_viz_test.cpp LIBS curbside::client opencv_imgcodecs opencv_videoio
                        TIMEOUT 120)
  add_dependencies(clients_viz_test ${clients_tools} curbside-viz)
endif()
