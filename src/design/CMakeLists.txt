# inshape::design: the certified designer (NLopt), the named designs and JSON design specs (they
# build the designer's constraints; nlohmann-json is compiled in, headers only).
include(sources.cmake)
inshape_library(inshape_design design ${inshape_design_sources})
target_link_libraries(inshape_design PUBLIC inshape_core
                      PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> NLoptCxx::NLoptCxx)
