# inshape::export's sources (src/export/CMakeLists.txt; the web build includes this list too). The
# printers also include the generated step text (step_text.inc, step_st.inc), made by the includer.
set(inshape_export_sources
  ${CMAKE_CURRENT_LIST_DIR}/describe.cpp
  ${CMAKE_CURRENT_LIST_DIR}/print_c.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cost_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/print_st.cpp
  ${CMAKE_CURRENT_LIST_DIR}/print_json.cpp)
