# Benchmark programs (`./curbside bench` runs them); executables go to ${PROJECT_BINARY_DIR}/bin.
add_executable(curbside-bench-service service_bench_main.cpp)
curbside_project_target(curbside-bench-service)
target_link_libraries(curbside-bench-service PRIVATE curbside::dds curbside::model CLI11::CLI11)
set_target_properties(curbside-bench-service PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_dependencies(curbside-bench-service curbsided curbside-dds-probe)
