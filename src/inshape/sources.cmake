# The umbrella's own sources (src/inshape/CMakeLists.txt).
set(inshape_umbrella_sources ${CMAKE_CURRENT_LIST_DIR}/c_api_vocabulary.cpp)
