# inshape::io: shaper files, report JSON and operator-trace CSV over core alone (nlohmann-json,
# headers only): no solver, so reading a trace does not bring NLopt in.
include(sources.cmake)
inshape_library(inshape_io io ${inshape_io_sources})
target_link_libraries(inshape_io PUBLIC inshape_core PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
