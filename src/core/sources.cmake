# inshape::core's sources (src/core/CMakeLists.txt; the web build includes this list too).
set(inshape_core_sources
  ${CMAKE_CURRENT_LIST_DIR}/mode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shaper.cpp
  ${CMAKE_CURRENT_LIST_DIR}/analysis.cpp
  ${CMAKE_CURRENT_LIST_DIR}/families/positive.cpp
  ${CMAKE_CURRENT_LIST_DIR}/families/negative.cpp
  ${CMAKE_CURRENT_LIST_DIR}/families/registry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/families/zv_zo_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/registry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/command.cpp
  ${CMAKE_CURRENT_LIST_DIR}/filter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/c_api.cpp)
# The real-time step (C99 text compiled by filter.cpp, printed by the exporters of src/export): the
# state, then the parts of the step in the order they are compiled (native.hpp includes them so).
set(inshape_step_sources ${CMAKE_CURRENT_LIST_DIR}/step/filter_state.h
  ${CMAKE_CURRENT_LIST_DIR}/step/filter_step.h ${CMAKE_CURRENT_LIST_DIR}/step/step_rings.h
  ${CMAKE_CURRENT_LIST_DIR}/step/step_split.h ${CMAKE_CURRENT_LIST_DIR}/step/step_guard.h
  ${CMAKE_CURRENT_LIST_DIR}/step/step_update.h ${CMAKE_CURRENT_LIST_DIR}/step/step_predict.h)
