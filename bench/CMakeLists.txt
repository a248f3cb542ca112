# Google Benchmark programs; `./curbside bench` runs them. Executables go to ${PROJECT_BINARY_DIR}/bin.
add_executable(curbside-bench-engine engine_benchmark.cpp)
curbside_project_target(curbside-bench-engine)
target_link_libraries(curbside-bench-engine PRIVATE curbside::model benchmark::benchmark Threads::Threads)
set_target_properties(curbside-bench-engine PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
