# curbside::dds_test_support — helpers for integration tests: child processes, test participants.
add_library(curbside_dds_test_support child_process.cpp test_participant.cpp)
add_library(curbside::dds_test_support ALIAS curbside_dds_test_support)
curbside_project_target(curbside_dds_test_support)
curbside_test_headers(curbside_dds_test_support)
target_link_libraries(curbside_dds_test_support PUBLIC curbside::dds GTest::gtest)
target_compile_definitions(curbside_dds_test_support PRIVATE CURBSIDE_BINARY_DIR="${PROJECT_BINARY_DIR}")

# curbside::malloc_counter — replaces the allocator in a test binary to count hot-path
# allocations (never linked under a sanitizer, whose runtime replaces the same functions).
if(NOT CURBSIDE_SANITIZE)
  add_library(curbside_malloc_counter STATIC malloc_counter.cpp)
  add_library(curbside::malloc_counter ALIAS curbside_malloc_counter)
  curbside_project_target(curbside_malloc_counter)
  curbside_test_headers(curbside_malloc_counter)
endif()
