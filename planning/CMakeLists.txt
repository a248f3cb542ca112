# curbside::planning — decision-level evaluation of a planner against the synthetic truth: each
# pedestrian's timeline, the measures of docs/planning.md, thresholds matched to a false-yield
# rate, trade-off curves. The library is DDS-free (data, eval); curbside-eval-planner (cli/)
# adds the planner's own policy (clients), the logistic baseline (baselines) and the figure
# (OpenCV), so it is built only with CURBSIDE_BUILD_TRAINING and CURBSIDE_BUILD_VIZ.
add_library(curbside_planning
  pedestrian_timelines.cpp
  decision_tally.cpp
  operating_point.cpp
)
add_library(curbside::planning ALIAS curbside_planning)
curbside_project_target(curbside_planning)
curbside_public_headers(curbside_planning planning)
target_link_libraries(curbside_planning PUBLIC curbside::data curbside::eval)

if(CURBSIDE_BUILD_VIZ)
  add_library(curbside_tradeoff_figure tradeoff_figure.cpp)
  curbside_project_target(curbside_tradeoff_figure)
  curbside_public_headers(curbside_tradeoff_figure planning)
  target_link_libraries(curbside_tradeoff_figure PUBLIC curbside::planning PRIVATE opencv_core opencv_imgproc
                                                                                   opencv_imgcodecs)
endif()

set(_eval_planner OFF)
if(CURBSIDE_BUILD_TRAINING AND CURBSIDE_BUILD_VIZ)
  set(_eval_planner ON)
  add_library(curbside_policy_decisions STATIC cli/curbside_policy_decisions.cpp cli/policy_search.cpp
                                               cli/live_decisions.cpp)
  curbside_project_target(curbside_policy_decisions)
  target_link_libraries(curbside_policy_decisions PUBLIC curbside::planning curbside::client
                                                  PRIVATE nlohmann_json::nlohmann_json)
  add_executable(curbside-eval-planner cli/eval_planner_main.cpp)
  curbside_project_target(curbside-eval-planner)
  target_compile_options(curbside-eval-planner PRIVATE ${CURBSIDE_NO_MAYBE_UNINITIALIZED})  # GCC 12 avx512 false positive under Eigen
  target_link_libraries(curbside-eval-planner PRIVATE curbside_policy_decisions curbside_tradeoff_figure
                                                      curbside::baselines CLI11::CLI11)
  set_target_properties(curbside-eval-planner PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
  # Live scoring (docs/planning.md, "Live scoring"): the planner's log of a replay, same scorer.
  add_executable(curbside-eval-live cli/eval_live_main.cpp)
  curbside_project_target(curbside-eval-live)
  target_link_libraries(curbside-eval-live PRIVATE curbside_policy_decisions CLI11::CLI11 nlohmann_json::nlohmann_json)
  set_target_properties(curbside-eval-live PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endif()

if(CURBSIDE_BUILD_TESTS)
  curbside_add_test(NAME planning_unit_tests LABEL unit
    SOURCES pedestrian_timelines_test.cpp decision_tally_test.cpp operating_point_test.cpp
    LIBS curbside::planning)
  if(CURBSIDE_BUILD_VIZ)
    curbside_add_test(NAME planning_figure_tests LABEL unit
      SOURCES tradeoff_figure_test.cpp
      LIBS curbside_tradeoff_figure opencv_core opencv_imgcodecs)
  endif()
  if(_eval_planner)
    curbside_add_test(NAME planning_policy_tests LABEL unit
      SOURCES cli/curbside_policy_decisions_test.cpp cli/policy_search_test.cpp cli/live_decisions_test.cpp
      LIBS curbside_policy_decisions)
    curbside_add_test(NAME planning_cli_tests LABEL golden TIMEOUT 180
      SOURCES cli/eval_planner_cli_test.cpp
      LIBS curbside::client nlohmann_json::nlohmann_json
      DEPENDS curbside-eval-planner curbside-synth curbside-demo-bundle curbside-data curbside-infer)
    file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/test-tmp")
    # curbside-sim end to end on a tiny tree: curbsided, the planner and the replay over loopback
    # (a domain of its own), then the live log scored against the offline answers.
    _curbside_next_domain(_live_domain)
    add_test(NAME planning_live_scoring_test
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/live_scoring_test.sh ${PROJECT_BINARY_DIR})
    set_tests_properties(planning_live_scoring_test PROPERTIES LABELS integration TIMEOUT 180
      ENVIRONMENT "SKIP_DEFAULT_XML=1;CURBSIDE_DDS_PROFILE=${CURBSIDE_LOOPBACK_PROFILE};CURBSIDE_DDS_DOMAIN=${_live_domain};CURBSIDE_REQUIRE_LOOPBACK=1")
    curbside_add_cli_test(NAME eval_planner_cli.bad_argument LABEL unit EXIT 2 MATCH "--target-false-yield"
      COMMAND $<TARGET_FILE:curbside-eval-planner> --features x --predictions y --out z --target-false-yield 2)
    curbside_add_cli_test(NAME eval_planner_cli.missing_features LABEL unit EXIT 2 MATCH "--features is required"
      COMMAND $<TARGET_FILE:curbside-eval-planner> --predictions y --out z)
    curbside_add_cli_test(NAME eval_planner_cli.missing_file LABEL unit EXIT 1 MATCH "no_such_features"
      COMMAND $<TARGET_FILE:curbside-eval-planner> --features ${PROJECT_BINARY_DIR}/test-tmp/no_such_features
              --predictions y --out ${PROJECT_BINARY_DIR}/test-tmp/eval_planner_never)
  endif()
endif()
