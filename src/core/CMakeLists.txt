# inshape::core: the standard library and Eigen only (tests/package/core_symbols.cmake checks it).
include(sources.cmake)
inshape_library(inshape_core core ${inshape_core_sources})
target_link_libraries(inshape_core PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
# The C API's header does not mark its API with INSHAPE_API yet (issue 14): default visibility keeps
# it exported. Everything else is hidden unless its declaration says INSHAPE_API.
set_source_files_properties(c_api.cpp PROPERTIES COMPILE_OPTIONS "-fvisibility=default")
