# inshape::export: the filter exporters (filter_export.hpp). They name shapers by spec string, so
# they sit above the whole vocabulary (inshape::spec).
# The exporters print the real-time step's own text (src/core/step/): embedded at build time, and
# translated to Structured Text by scripts/step_to_st.py (Debian's python3, no packages).
include(sources.cmake)
include(${PROJECT_SOURCE_DIR}/src/core/sources.cmake)  # inshape_step_sources
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
list(GET inshape_step_sources 0 step_state)
set(step_parts ${inshape_step_sources})
list(REMOVE_AT step_parts 0)
string(REPLACE ";" "," step_parts "${step_parts}")  # one -D value: the parts, comma-separated
add_custom_command(OUTPUT ${generated}/step_text.inc
  COMMAND ${CMAKE_COMMAND} -DOUT=${generated}/step_text.inc -DSTATE=${step_state} -DSTEP=${step_parts}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_step.cmake
  DEPENDS ${inshape_step_sources} ${PROJECT_SOURCE_DIR}/cmake/embed_step.cmake VERBATIM)
add_custom_command(OUTPUT ${generated}/step_st.inc
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/step_to_st.py ${inshape_step_sources}
          -o ${generated}/step_st.inc
  DEPENDS ${inshape_step_sources} ${PROJECT_SOURCE_DIR}/scripts/step_to_st.py VERBATIM)
inshape_library(inshape_export export ${inshape_export_sources} ${generated}/step_text.inc ${generated}/step_st.inc)
target_include_directories(inshape_export PRIVATE ${generated})
target_link_libraries(inshape_export PUBLIC inshape_core inshape_spec PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# filter_export.hpp does not mark its API with INSHAPE_API yet (issue 14): default visibility keeps it exported.
set_source_files_properties(${inshape_export_sources} PROPERTIES COMPILE_OPTIONS "-fvisibility=default")
