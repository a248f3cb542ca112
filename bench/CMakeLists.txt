# Google Benchmark programs; `./curbside bench` runs them. Executables go to ${PROJECT_BINARY_DIR}/bin.
#   curbside-bench-engine           the Eigen engine alone (always built)
#   curbside-bench-service          curbsided end to end vs a bare DDS echo, in one run
#   curbside-bench-engine-vs-torch  engine + the trainer's LibTorch module on the same weights,
#                                   in one run (CURBSIDE_BUILD_TRAINING only)
#   curbside-bench-streaming        the streaming feature extractor, per pedestrian-tick
add_executable(curbside-bench-engine engine_benchmark.cpp)
curbside_project_target(curbside-bench-engine)
target_link_libraries(curbside-bench-engine PRIVATE curbside::model benchmark::benchmark_main Threads::Threads)
set_target_properties(curbside-bench-engine PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

add_executable(curbside-bench-streaming streaming_extractor_benchmark.cpp)
curbside_project_target(curbside-bench-streaming)
target_link_libraries(curbside-bench-streaming PRIVATE curbside::data benchmark::benchmark_main Threads::Threads)
set_target_properties(curbside-bench-streaming PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(CURBSIDE_BUILD_TRAINING)
  add_executable(curbside-bench-engine-vs-torch engine_benchmark.cpp torch_benchmark.cpp)
  curbside_project_target(curbside-bench-engine-vs-torch)
  target_link_libraries(curbside-bench-engine-vs-torch PRIVATE curbside::model curbside::train
                        benchmark::benchmark_main Threads::Threads)
  set_target_properties(curbside-bench-engine-vs-torch PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endif()

add_executable(curbside-bench-service service_bench_main.cpp)
curbside_project_target(curbside-bench-service)
target_link_libraries(curbside-bench-service PRIVATE curbside::dds curbside::model CLI11::CLI11)
set_target_properties(curbside-bench-service PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_dependencies(curbside-bench-service curbsided curbside-dds-probe)
