# inshape::spec's sources (src/spec/CMakeLists.txt; the web build includes this list too).
set(inshape_spec_sources ${CMAKE_CURRENT_LIST_DIR}/spec.cpp)
