# inshape::inshape, the umbrella: every layer but identify, and the C API's whole shaper vocabulary
# (c_api_vocabulary.cpp; src/core/detail/c_api_registry.hpp explains the split).
include(sources.cmake)
inshape_library(inshape inshape ${inshape_umbrella_sources})
target_link_libraries(inshape PUBLIC inshape_core inshape_design inshape_sim inshape_io inshape_spec inshape_export)
