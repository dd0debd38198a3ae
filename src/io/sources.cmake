# inshape::io's sources (src/io/CMakeLists.txt; the web build includes this list too).
set(inshape_io_sources
  ${CMAKE_CURRENT_LIST_DIR}/shaper_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report_json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trace_csv.cpp)
