# Test registration helpers. Labels say what a test is:
#   unit         one program, in-process, seconds          golden    fixed inputs against checked-in
#   integration  real DDS participants in processes                  outputs, or a run of our tools
#   training     LibTorch training runs and parity          package   the installed tree and the .deb
#   lint         the tree's own habits (format, usage lines)
# `./curbside test --quick` runs unit, golden and lint.
#
#   curbside_add_test(NAME n SOURCES a.cpp b.cpp LIBS curbside::model LABEL unit [DEPENDS tool...])
#     Unit/golden tests: each GoogleTest case becomes its own CTest entry. DEPENDS: the tools the
#     program runs, built before it.
#   curbside_add_dds_test(NAME n SOURCES ... LIBS ... [TIMEOUT s])
#     Integration tests over real DDS: one CTest entry per program, with its own DDS domain id,
#     SKIP_DEFAULT_XML=1 and the loopback profile, so parallel tests never share a domain and no
#     participant can fall back to the library's default (multicast) transports.

include(GoogleTest)

# Test code includes its shared helpers as "tests/<folder>/…" (tests/support, the harnesses).
set(CURBSIDE_TEST_INCLUDE_ROOT "${PROJECT_BINARY_DIR}/include-roots/tests")
file(MAKE_DIRECTORY "${CURBSIDE_TEST_INCLUDE_ROOT}")
file(CREATE_LINK "${PROJECT_SOURCE_DIR}/tests" "${CURBSIDE_TEST_INCLUDE_ROOT}/tests" SYMBOLIC)
function(curbside_test_headers tgt)
  target_include_directories(${tgt} PRIVATE "${CURBSIDE_TEST_INCLUDE_ROOT}")
endfunction()

set(CURBSIDE_LOOPBACK_PROFILE "${PROJECT_SOURCE_DIR}/deploy/profiles/loopback.xml")
set(CURBSIDE_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/tests/fixtures")
set(CURBSIDE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared")
# Sanitizer runtime options for every test process (children inherit them).
set(CURBSIDE_SANITIZER_ENV "")
if(CURBSIDE_SANITIZE STREQUAL "thread")
  list(APPEND CURBSIDE_SANITIZER_ENV
    "TSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizers/tsan.supp halt_on_error=0 exitcode=66 second_deadlock_stack=1")
endif()
if(CURBSIDE_SANITIZE MATCHES "address")
  list(APPEND CURBSIDE_SANITIZER_ENV
    # new_delete_type_mismatch=0: Debian's Fast DDS 2.9.1 deletes its StatisticsReaderImpl
    # through a base pointer of a smaller type (seen on every participant destruction, inside
    # the library). ASan cannot scope this check to one library, so it is off for the process.
    "ASAN_OPTIONS=detect_leaks=1 abort_on_error=0 exitcode=66 new_delete_type_mismatch=0"
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan.supp")
endif()
if(CURBSIDE_SANITIZE MATCHES "undefined")
  list(APPEND CURBSIDE_SANITIZER_ENV
    "UBSAN_OPTIONS=print_stacktrace=1 halt_on_error=1 suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizers/ubsan.supp")
endif()

# Domain ids are handed out one per DDS test program, in registration order, from
# CURBSIDE_TEST_DOMAIN_BASE. Two build trees testing at the same time on one host must use bases
# far enough apart, or their tests share domains and see each other's samples (seen: a lifecycle
# test counting 1143 answers for 30 frames).
# Every id stays below CURBSIDE_TEST_DOMAIN_LIMIT: a domain's well-known ports (7400 + 250 d + 10
# + 2 p, participant index p up to 31) must lie below the host's ephemeral port range, or any
# socket the kernel hands a random port (Cyclone reads its own) can sit on another test's port.
# Fast DDS 2.9 ignores the domain id in discovery, so that socket's owner then talks to the other
# domain: seen once, the Cyclone producer of domain 117 receiving the domain-116 fuzzer's traffic
# while that test's curbsided aborted in Fast DDS (docs/notes/dds-domains.md).
set(CURBSIDE_TEST_DOMAIN_BASE 50 CACHE STRING "first DDS domain id of this tree's integration tests")
set(_ephemeral_low 32768)  # Linux's default net.ipv4.ip_local_port_range starts here
if(EXISTS /proc/sys/net/ipv4/ip_local_port_range)
  file(READ /proc/sys/net/ipv4/ip_local_port_range _range)
  string(REGEX MATCH "^[0-9]+" _ephemeral_low "${_range}")
endif()
math(EXPR CURBSIDE_TEST_DOMAIN_LIMIT "(${_ephemeral_low} - 7400 - 10 - 2 * 31 - 1) / 250")
if(CURBSIDE_TEST_DOMAIN_LIMIT GREATER 99)
  set(CURBSIDE_TEST_DOMAIN_LIMIT 99)  # 99 is the unit tests' (curbside_add_test)
endif()
set_property(GLOBAL PROPERTY CURBSIDE_NEXT_DOMAIN ${CURBSIDE_TEST_DOMAIN_BASE})

# A sanitizer stage runs only some unit/golden programs (./curbside's SANITIZER_TESTS_<kind>);
# building the others there costs CI minutes for nothing. Integration programs are always built.
set(CURBSIDE_UNIT_TESTS "" CACHE STRING
  "regex: build only the unit/golden test programs whose names match it (empty: all)")

# TIMEOUTs are set for the Release tree, and sanitizer builds run the same tests several times
# slower, so there each limit is tripled (docs/building.md). A hang still ends in bounded time.
function(_curbside_timeout out given)
  if(NOT given)
    set(given 300)
  endif()
  if(CURBSIDE_SANITIZE)
    math(EXPR given "${given} * 3")
  endif()
  set(${out} ${given} PARENT_SCOPE)
endfunction()

function(_curbside_test_executable name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  curbside_project_target(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  curbside_test_headers(${name})
  target_compile_definitions(${name} PRIVATE
    CURBSIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CURBSIDE_TEST_DATA_DIR="${CURBSIDE_TEST_DATA_DIR}"
    CURBSIDE_SHARED_DIR="${CURBSIDE_SHARED_DIR}"
    CURBSIDE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Tests that bound memory or time skip those bounds under instrumentation. The compilers'
  # own macros disagree (clang 14 defines neither __SANITIZE_ADDRESS__ nor __SANITIZE_THREAD__),
  # so the build says it.
  if(CURBSIDE_SANITIZE)
    target_compile_definitions(${name} PRIVATE CURBSIDE_SANITIZED=1)
  endif()
endfunction()

function(curbside_add_test)
  cmake_parse_arguments(T "" "NAME;LABEL;TIMEOUT" "SOURCES;LIBS;DEPENDS" ${ARGN})
  if(NOT T_LABEL MATCHES "^(unit|golden|training)$")
    message(FATAL_ERROR "curbside_add_test(${T_NAME}): LABEL must be unit, golden or training")
  endif()
  if(CURBSIDE_UNIT_TESTS AND NOT T_NAME MATCHES "${CURBSIDE_UNIT_TESTS}")
    return()
  endif()
  _curbside_timeout(T_TIMEOUT "${T_TIMEOUT}")
  _curbside_test_executable(${T_NAME} SOURCES ${T_SOURCES} LIBS ${T_LIBS})
  if(T_DEPENDS)
    add_dependencies(${T_NAME} ${T_DEPENDS})
  endif()
  # Unit tests that touch DDS at all share domain 99 and stay on loopback. The environment goes
  # through a launcher because gtest_discover_tests (CMake 3.25) splits list-valued properties.
  set_property(TARGET ${T_NAME} PROPERTY CROSSCOMPILING_EMULATOR
    ${CMAKE_COMMAND} -E env SKIP_DEFAULT_XML=1 "CURBSIDE_DDS_PROFILE=${CURBSIDE_LOOPBACK_PROFILE}"
    CURBSIDE_DDS_DOMAIN=99 CURBSIDE_REQUIRE_LOOPBACK=1 ${CURBSIDE_SANITIZER_ENV})
  gtest_discover_tests(${T_NAME}
    TEST_PREFIX "${T_NAME}."
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# The next free DDS domain id of this tree's integration tests.
function(_curbside_next_domain out)
  get_property(domain GLOBAL PROPERTY CURBSIDE_NEXT_DOMAIN)
  if(NOT domain LESS CURBSIDE_TEST_DOMAIN_LIMIT)
    message(FATAL_ERROR "test domain ${domain}: ids must stay below ${CURBSIDE_TEST_DOMAIN_LIMIT} (99 is the unit "
      "tests'; higher ids have ports in this host's ephemeral port range, from ${_ephemeral_low}); lower "
      "CURBSIDE_TEST_DOMAIN_BASE (the default is 50; a tree configured before that keeps 100 in its cache: "
      "-DCURBSIDE_TEST_DOMAIN_BASE=50)")
  endif()
  math(EXPR next "${domain} + 1")
  set_property(GLOBAL PROPERTY CURBSIDE_NEXT_DOMAIN ${next})
  set(${out} ${domain} PARENT_SCOPE)
endfunction()

function(curbside_add_dds_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  _curbside_timeout(T_TIMEOUT "${T_TIMEOUT}")
  _curbside_next_domain(domain)
  _curbside_test_executable(${T_NAME} SOURCES ${T_SOURCES} LIBS ${T_LIBS} curbside::dds_test_support)
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  # COST: started before the unit tests (ctest runs higher costs first). They are the long ones,
  # mostly waiting on DDS and timers, so the short unit tests fill the other job slot around them;
  # a clean clone has no CTestCostData and would start them in declaration order, at the end.
  set_tests_properties(${T_NAME} PROPERTIES
    LABELS integration TIMEOUT ${T_TIMEOUT} COST 60
    ENVIRONMENT "SKIP_DEFAULT_XML=1;CURBSIDE_DDS_PROFILE=${CURBSIDE_LOOPBACK_PROFILE};CURBSIDE_DDS_DOMAIN=${domain};CURBSIDE_REQUIRE_LOOPBACK=1;${CURBSIDE_SANITIZER_ENV}")
endfunction()

# curbside_add_script_test(NAME n COMMAND script args... [TIMEOUT s])
#   The installed package's test (label package): a script with its own DDS domain on loopback.
#   Release tree only: it installs the tree and builds against it without sanitizer flags.
function(curbside_add_script_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "COMMAND;DEPENDS" ${ARGN})
  if(CURBSIDE_SANITIZE)
    return()
  endif()
  _curbside_next_domain(domain)
  add_test(NAME ${T_NAME} COMMAND ${T_COMMAND})
  set_tests_properties(${T_NAME} PROPERTIES
    LABELS package TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "SKIP_DEFAULT_XML=1;CURBSIDE_DDS_PROFILE=${CURBSIDE_LOOPBACK_PROFILE};CURBSIDE_DDS_DOMAIN=${domain};CURBSIDE_REQUIRE_LOOPBACK=1")
endfunction()


# curbside_add_cli_test(NAME n LABEL l EXIT code [MATCH regex] COMMAND tool args...)
#   Runs a tool once; passes only on exactly that exit code and (if given) output matching MATCH.
function(curbside_add_cli_test)
  cmake_parse_arguments(T "" "NAME;LABEL;EXIT;MATCH" "COMMAND" ${ARGN})
  set(match_arg "")
  if(DEFINED T_MATCH)
    set(match_arg "-DMATCH=${T_MATCH}")
  endif()
  add_test(NAME ${T_NAME}
    COMMAND ${CMAKE_COMMAND} -DEXIT=${T_EXIT} ${match_arg} -P "${PROJECT_SOURCE_DIR}/cmake/ExpectExit.cmake"
            -- ${T_COMMAND})
  set_tests_properties(${T_NAME} PROPERTIES LABELS ${T_LABEL} TIMEOUT 60)
endfunction()
