# inshape::spec: the full shaper vocabulary (spec.hpp): the families of core, the named designs of
# design, @FILE impulse files of io and sweep cases (sim scenarios, spec.hpp sweep_case).
include(sources.cmake)
inshape_library(inshape_spec spec ${inshape_spec_sources})
target_link_libraries(inshape_spec PUBLIC inshape_core inshape_design inshape_sim inshape_io)
