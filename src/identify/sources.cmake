# inshape::identify's sources (src/identify/CMakeLists.txt).
set(inshape_identify_sources
  ${CMAKE_CURRENT_LIST_DIR}/trace.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fft.cpp
  ${CMAKE_CURRENT_LIST_DIR}/free_decay.cpp
  ${CMAKE_CURRENT_LIST_DIR}/spectrum.cpp
  ${CMAKE_CURRENT_LIST_DIR}/recommend.cpp
  ${CMAKE_CURRENT_LIST_DIR}/klipper.cpp
  ${CMAKE_CURRENT_LIST_DIR}/excitation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/klipper_psd.cpp)
