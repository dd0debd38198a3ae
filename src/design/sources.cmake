# inshape::design's sources (src/design/CMakeLists.txt; the web build includes this list too).
set(inshape_design_sources
  ${CMAKE_CURRENT_LIST_DIR}/problem.cpp
  ${CMAKE_CURRENT_LIST_DIR}/designer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/named_registry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/maps.cpp
  ${CMAKE_CURRENT_LIST_DIR}/spec_json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/spec_checks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/problem_setup.cpp
  ${CMAKE_CURRENT_LIST_DIR}/certify.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slsqp.cpp
  ${CMAKE_CURRENT_LIST_DIR}/starts.cpp
  ${CMAKE_CURRENT_LIST_DIR}/multistart.cpp
  ${CMAKE_CURRENT_LIST_DIR}/map_starts.cpp
  ${CMAKE_CURRENT_LIST_DIR}/named_designs.cpp)
