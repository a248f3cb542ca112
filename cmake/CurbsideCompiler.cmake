# Compiler settings shared by every Curbside target.
#   curbside_project_target(tgt)        - warnings-as-errors and the chosen ISA, for code we write.
#   curbside_public_headers(tgt layer)  - tgt publishes its folder's headers as "curbside/<layer>/…".
# Sanitizers apply to the whole tree (including generated code) so instrumentation is consistent.

set(_curbside_sanitizers "" address thread undefined address+undefined)
if(NOT CURBSIDE_SANITIZE IN_LIST _curbside_sanitizers)
  message(FATAL_ERROR "CURBSIDE_SANITIZE='${CURBSIDE_SANITIZE}': expected one of address, thread, undefined, address+undefined")
endif()
if(CURBSIDE_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
elseif(CURBSIDE_SANITIZE STREQUAL "address+undefined")
  # One tree for both: UBSan costs little beside ASan, and CI builds one tree instead of two.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(CURBSIDE_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
elseif(CURBSIDE_SANITIZE STREQUAL "undefined")
  add_compile_options(-fsanitize=undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=undefined)
endif()
if(CURBSIDE_SANITIZE)
  # Line tables only: enough for file:line in sanitizer reports, and a third less compile time
  # than full -g (measured on dds/participant.cpp under ASan: 14.3 s -> 9.6 s, object 5.4 -> 1.3 MB).
  add_compile_options(-g1)
  # -O1, as the sanitizers' own docs advise: instrumented -O3 code takes about twice as long to
  # compile (clients/cli/load_main.cpp under ASan: 42.3 s at -O3, 22.5 s at -O1), and the tests
  # run no slower (docs/building.md). NDEBUG stays, so the checked code is the shipped code.
  set(CMAKE_CXX_FLAGS_RELEASE "-O1 -DNDEBUG")
  set(CMAKE_C_FLAGS_RELEASE "-O1 -DNDEBUG")
endif()

set(_curbside_arches native x86-64-v3 x86-64)
if(NOT CURBSIDE_ARCH IN_LIST _curbside_arches)
  message(FATAL_ERROR "CURBSIDE_ARCH='${CURBSIDE_ARCH}': expected one of ${_curbside_arches}")
endif()

# GCC 12 raises false -Wmaybe-uninitialized warnings inside its own avx512fintrin.h (the
# _mm512_undefined_ps pass-through operand) wherever Eigen's AVX-512 packet code is inlined. Code
# that inlines it turns the warning off with this; clang has neither the false positive nor the flag.
set(CURBSIDE_NO_MAYBE_UNINITIALIZED "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")

function(curbside_project_target tgt)
  target_compile_options(${tgt} PRIVATE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor
                                        -Wcast-align -Wunused -Woverloaded-virtual -Werror
                                        -march=${CURBSIDE_ARCH})
  if(CURBSIDE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # At -O1 GCC 12 reports its own avx512fintrin.h `__m512 __Y = __Y;` as used uninitialized
    # wherever Eigen inlines AVX-512 code. The Release tree keeps these warnings as errors.
    target_compile_options(${tgt} PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
endfunction()

# Each library's include root is a folder of the build tree holding one link, curbside/<layer>,
# to the library's source folder. A target sees another layer's headers only by linking that
# layer's library, so an include across a link docs/architecture.md does not draw fails to compile.
# Installed, the same headers live under <prefix>/include/curbside/<layer>/.
function(curbside_public_headers tgt layer)
  set(root "${PROJECT_BINARY_DIR}/include-roots/${layer}")
  file(MAKE_DIRECTORY "${root}/curbside")
  file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}" "${root}/curbside/${layer}" SYMBOLIC)
  target_include_directories(${tgt} PUBLIC "$<BUILD_INTERFACE:${root}>")
endfunction()
