# Foreign-writer fuzz (issue 23, README.md): curbside-foreign-fuzz, a Cyclone DDS C program whose
# types idlc generates from idl/curbside.idl at build time and which links no Curbside library, and
# the GoogleTest driver that runs it against curbsided.
# Debian: cyclonedds-dev (library, CMake package, idlc_generate) and cyclonedds-tools (idlc),
# found in cmake/CurbsideDependencies.cmake.

# C types for the project's IDL: an interface target carrying curbside.c/.h, compiled once into
# a static library without our warnings (generated code is not ours, like curbside::idl).
idlc_generate(TARGET curbside_foreign_idl_sources FILES "${PROJECT_SOURCE_DIR}/idl/curbside.idl")
add_library(curbside_foreign_idl STATIC)
target_link_libraries(curbside_foreign_idl PRIVATE curbside_foreign_idl_sources PUBLIC CycloneDDS::ddsc)
target_include_directories(curbside_foreign_idl SYSTEM PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
target_compile_options(curbside_foreign_idl PRIVATE -w)

add_executable(curbside-foreign-fuzz
  fuzz/main.c fuzz/options.c fuzz/endpoints.c fuzz/raw_sertype.c fuzz/cdr_writer.c fuzz/frame_gen.c
  fuzz/fuzz_ctx.c fuzz/malformed.c fuzz/wellformed.c fuzz/answer_check.c fuzz/selfcheck.c common/peer_endpoints.c common/parse_number.c)
# C11 with GNU extensions: Cyclone's headers use `asm`. Not curbside_project_target(): its flag
# set is C++'s (-Wnon-virtual-dtor ...), and this program must not see the project's include root.
set_target_properties(curbside-foreign-fuzz PROPERTIES
  C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS ON
  RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
target_compile_options(curbside-foreign-fuzz PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(curbside-foreign-fuzz PRIVATE curbside_foreign_idl m)
# Under ThreadSanitizer the fuzz program stays uninstrumented: TSan checks curbsided, and Cyclone's
# own (uninstrumented) threads hand our serdata around with synchronisation TSan cannot see.
if(CURBSIDE_SANITIZE STREQUAL "thread")
  foreach(t curbside_foreign_idl curbside-foreign-fuzz)
    target_compile_options(${t} PRIVATE -fno-sanitize=thread)
    target_link_options(${t} PRIVATE -fno-sanitize=thread)
  endforeach()
endif()

# The send rate and the RSS bound per build flavour, from runs on this 2-vCPU machine (the test
# prints both every run). Release: 112,500 samples in 28 s at 4000/s, the whole test 38-39 s;
# curbsided's RSS grew by 7.9-10.7 MiB over its post-start-up RSS (36.4 MiB) in five runs, so
# +64 MiB leaves a 6x margin for a busier machine. Sanitizer builds send a quarter of the samples
# (25,000 malformed, every kind still thousands of times: main.c deals the kinds round-robin) at
# 1000/s: the full set took 112 s there, the long pole of each sanitizer stage (TIMEOUTs are
# tripled there). The RSS figures below are for the full set. ThreadSanitizer: +60 MiB in one run (150 -> 212 MiB), bound
# +256 MiB. AddressSanitizer: +449 MiB in one run (57 -> 506 MiB): it keeps 256 MiB of freed
# memory in quarantine and its allocator's slabs on top, so its bound, +768 MiB, checks only that
# nothing grows without limit; the Release bound is the one that measures the service.
# Under a sanitizer the two cores are slower than the hostile load: vehicle 1 may then be
# answered OVERLOADED (an older frame shed for its newer one) and later, so those runs allow
# both (every second must still have OK answers); Release allows neither.
if(CURBSIDE_SANITIZE)
  set(foreign_malformed 25000)
else()
  set(foreign_malformed 100000)
endif()
if(CURBSIDE_SANITIZE MATCHES "address")
  set(foreign_fuzz_rate_hz 1000)
  set(foreign_rss_growth_mib 768)
elseif(CURBSIDE_SANITIZE)
  set(foreign_fuzz_rate_hz 1000)
  set(foreign_rss_growth_mib 256)
else()
  set(foreign_fuzz_rate_hz 4000)
  set(foreign_rss_growth_mib 64)
endif()
if(CURBSIDE_SANITIZE)
  set(foreign_max_latency_s 10.0)
  set(foreign_allow_shed 1)
else()
  set(foreign_max_latency_s 2.0)
  set(foreign_allow_shed 0)
endif()

curbside_add_dds_test(NAME foreign_fuzz_test SOURCES foreign_fuzz_test.cpp
  LIBS curbside::service curbside::model TIMEOUT 180)
add_dependencies(foreign_fuzz_test curbsided curbside-foreign-fuzz)
target_compile_definitions(foreign_fuzz_test PRIVATE
  CURBSIDE_FOREIGN_CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclone_loopback.xml"
  CURBSIDE_FOREIGN_MALFORMED=${foreign_malformed}
  CURBSIDE_FOREIGN_FUZZ_RATE_HZ=${foreign_fuzz_rate_hz}
  CURBSIDE_FOREIGN_RSS_GROWTH_MIB=${foreign_rss_growth_mib}
  CURBSIDE_FOREIGN_MAX_LATENCY_S=${foreign_max_latency_s}
  CURBSIDE_FOREIGN_ALLOW_SHED=${foreign_allow_shed})

# A producer that is not Curbside (issue 24, README.md "The foreign producer"):
# curbside-foreign-producer, a Cyclone DDS C program on the same idlc types, publishes a script of
# raw observations at 30 Hz and logs the answers; foreign_observations_test compares every p_cal
# with the offline pipeline's. Built like the fuzz program, and uninstrumented under
# ThreadSanitizer for the same reason.
add_executable(curbside-foreign-producer producer/main.c producer/script.c producer/answers.c
  common/peer_endpoints.c common/parse_number.c)
set_target_properties(curbside-foreign-producer PROPERTIES
  C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS ON
  RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
target_compile_options(curbside-foreign-producer PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(curbside-foreign-producer PRIVATE curbside_foreign_idl m)
if(CURBSIDE_SANITIZE STREQUAL "thread")
  target_compile_options(curbside-foreign-producer PRIVATE -fno-sanitize=thread)
  target_link_options(curbside-foreign-producer PRIVATE -fno-sanitize=thread)
endif()

curbside_add_dds_test(NAME foreign_observations_test SOURCES foreign_observations_test.cpp
  LIBS curbside::service curbside::model curbside::client curbside::synth TIMEOUT 120)
add_dependencies(foreign_observations_test curbsided curbside-foreign-producer)
target_compile_definitions(foreign_observations_test PRIVATE
  CURBSIDE_FOREIGN_CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclone_loopback.xml")
