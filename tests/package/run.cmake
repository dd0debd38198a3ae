# Installs inshape into a scratch prefix, then configures, builds and runs a project that uses
# find_package(inshape COMPONENTS c) with one program per component (inshape::core, ::design, ::sim,
# ::io, ::spec, ::export, ::identify and the umbrella inshape::inshape), each linking only its target.
set(prefix ${BUILD}/package-test/prefix)
set(consumer_build ${BUILD}/package-test/consumer)
file(REMOVE_RECURSE ${BUILD}/package-test)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix} RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/package/consumer -B ${consumer_build}
                        -DCMAKE_PREFIX_PATH=${prefix} RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${consumer_build} RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
foreach(program consumer consumer_core consumer_design consumer_sim consumer_io consumer_spec consumer_export consumer_identify)
  execute_process(COMMAND ${consumer_build}/${program} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(rc)
    message(FATAL_ERROR "${program} failed: ${rc} ${out}")
  endif()
  message(STATUS "${program}: ${out}")
endforeach()
# inshape::core links no solver, ODE or JSON library (shared builds: its NEEDED entries).
if(EXISTS ${prefix}/lib/libinshape_core.so)
  execute_process(COMMAND readelf -d ${prefix}/lib/libinshape_core.so OUTPUT_VARIABLE dynamic)
  if(dynamic MATCHES "nlopt|boost|fmt|json")
    message(FATAL_ERROR "libinshape_core.so depends on a library it must not need:\n${dynamic}")
  endif()
endif()
# inshape::io reads traces and files over core alone: no solver (NLopt) and not the designer.
if(EXISTS ${prefix}/lib/libinshape_io.so)
  execute_process(COMMAND readelf -d ${prefix}/lib/libinshape_io.so OUTPUT_VARIABLE dynamic)
  if(dynamic MATCHES "nlopt|inshape_design|boost")
    message(FATAL_ERROR "libinshape_io.so depends on a library it must not need:\n${dynamic}")
  endif()
  if(NOT dynamic MATCHES "libinshape_core")
    message(FATAL_ERROR "libinshape_io.so does not link libinshape_core (is this the io library?):\n${dynamic}")
  endif()
endif()

# The Python package installs beside the library and imports from the prefix.
if(PYTHON AND EXISTS ${prefix}/lib/python3/dist-packages/inshape)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/lib/python3/dist-packages
                          ${PYTHON} -c "import inshape; s = inshape.design('zv'); assert abs(s.times[1] - 0.5) < 1e-12"
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "the installed Python package does not import: ${rc}")
  endif()
  message(STATUS "installed Python package imports")
endif()
