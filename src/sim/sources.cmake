# inshape::sim's sources (src/sim/CMakeLists.txt; the web build includes this list too).
set(inshape_sim_sources
  ${CMAKE_CURRENT_LIST_DIR}/crane.cpp
  ${CMAKE_CURRENT_LIST_DIR}/crane_stepper.cpp
  ${CMAKE_CURRENT_LIST_DIR}/metrics.cpp)
