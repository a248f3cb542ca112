# curbsided over real DDS (loopback): each program spawns the service as a child process.
set(service_test_libs curbside::service curbside::model)
curbside_add_dds_test(NAME service_dds_test SOURCES service_dds_test.cpp LIBS ${service_test_libs} TIMEOUT 120)
add_dependencies(service_dds_test curbsided curbside-infer)
curbside_add_dds_test(NAME service_lifecycle_test SOURCES service_lifecycle_test.cpp LIBS ${service_test_libs} PkgConfig::HTTPLIB TIMEOUT 120)
add_dependencies(service_lifecycle_test curbsided)
curbside_add_dds_test(NAME service_overload_test SOURCES service_overload_test.cpp LIBS ${service_test_libs} TIMEOUT 120)
add_dependencies(service_overload_test curbsided)
curbside_add_dds_test(NAME service_intake_test SOURCES service_intake_test.cpp LIBS ${service_test_libs} TIMEOUT 180)
add_dependencies(service_intake_test curbsided)
curbside_add_dds_test(NAME service_observations_test SOURCES service_observations_test.cpp
                      LIBS ${service_test_libs} curbside::client curbside::synth TIMEOUT 180)
add_dependencies(service_observations_test curbsided)
