# Embeds the real-time step's source (src/core/step/*.h) in the library as C++ raw strings, so that
# `inshape export --format c` prints the very text the native filter compiles (src/export/print_c.cpp).
# -DOUT=file -DSTATE=filter_state.h -DSTEP="filter_step.h;step_rings.h;..." (the parts, in order:
# src/core/sources.cmake inshape_step_sources); kStepCode is their concatenation, each part as it is.
file(READ ${STATE} state)
set(step "")
string(REPLACE "," ";" parts "${STEP}")
foreach(part IN LISTS parts)
  file(READ ${part} one)
  string(APPEND step "${one}")
endforeach()
set(text "// Generated from src/core/step/ by cmake/embed_step.cmake: do not edit.\n")
string(APPEND text "static const char kStepState[] = R\"ISF_TEXT(${state})ISF_TEXT\";\n")
string(APPEND text "static const char kStepCode[] = R\"ISF_TEXT(${step})ISF_TEXT\";\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
  if(old STREQUAL text)
    return()
  endif()
endif()
file(WRITE ${OUT} "${text}")
