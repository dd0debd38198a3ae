# inshape::core must not contain or need a solver, ODE or JSON symbol: `nm` on the library
# (shared or static) lists no nlopt, boost or nlohmann symbol, defined or undefined, and no CSV
# reader (I/O lives in inshape::io, issue 11).
execute_process(COMMAND nm -C ${LIBRARY} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "nm ${LIBRARY} failed: ${rc}")
endif()
string(REGEX MATCHALL "[^\n]*(nlopt|boost|nlohmann|TraceCsvReader|read_velocity_csv|shaper_from_csv)[^\n]*" bad "${symbols}")
if(bad)
  list(LENGTH bad count)
  list(SUBLIST bad 0 5 first)
  message(FATAL_ERROR "${LIBRARY}: ${count} nlopt/boost/nlohmann symbols (or CSV readers), e.g. ${first}")
endif()
string(REGEX MATCHALL "inshape::" ours "${symbols}")
list(LENGTH ours count)
if(count LESS 50)
  message(FATAL_ERROR "${LIBRARY}: only ${count} inshape symbols; is this the core library?")
endif()
message(STATUS "${LIBRARY}: no nlopt/boost/nlohmann symbol, ${count} inshape symbols")
