# Model command-line tools; executables go to ${PROJECT_BINARY_DIR}/bin.
function(curbside_model_tool name source)
  add_executable(${name} ${source})
  curbside_project_target(${name})
  target_link_libraries(${name} PRIVATE curbside::model)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endfunction()

curbside_model_tool(curbside-make-model-fixtures make_model_fixtures.cpp)
