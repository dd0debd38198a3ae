# inshape::sim: crane models and the paper's metrics (Boost.Odeint, headers only).
include(sources.cmake)
inshape_library(inshape_sim sim ${inshape_sim_sources})
target_link_libraries(inshape_sim PUBLIC inshape_core
                      PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:Boost::headers> Threads::Threads)
