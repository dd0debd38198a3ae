# Compiles every generated C file in DIR with CC and the strict flags (ctest export_c_strict_*).
file(GLOB sources ${DIR}/*.c)
if(NOT sources)
  message(FATAL_ERROR "no generated C files in ${DIR}")
endif()
foreach(src ${sources})
  execute_process(COMMAND ${CC} -std=c99 -Wall -Wextra -Werror -pedantic -O2 -c ${src} -o /dev/null
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${CC} failed on ${src}:\n${out}${err}")
  endif()
  message(STATUS "${CC}: ${src} compiles warning-free")
endforeach()
