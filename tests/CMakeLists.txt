# Cross-component tests: real DDS over loopback, end-to-end, golden outputs.
add_subdirectory(support)
add_subdirectory(dds)
add_subdirectory(parity)
add_subdirectory(streaming)
add_subdirectory(service)
add_subdirectory(clients)
add_subdirectory(deploy)
add_subdirectory(security)
add_subdirectory(foreign)
add_subdirectory(package)

# Habits a machine checks (label lint; once, in the Release tree): the tree is clang-formatted,
# and every header's usage lines call what the headers declare.
if(NOT CURBSIDE_SANITIZE)
  add_test(NAME lint_format COMMAND "${PROJECT_SOURCE_DIR}/scripts/check-format")
  add_test(NAME lint_usage_lines COMMAND python3 "${PROJECT_SOURCE_DIR}/scripts/check-usage-lines" "${PROJECT_SOURCE_DIR}")
  # docs/clients.md shows the example programs of clients/examples/ verbatim.
  add_test(NAME lint_doc_examples COMMAND python3 "${PROJECT_SOURCE_DIR}/scripts/check-doc-examples" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(lint_format lint_usage_lines lint_doc_examples PROPERTIES LABELS lint TIMEOUT 120)
endif()
