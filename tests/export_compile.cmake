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

# The generated filter refuses a -ffast-math / -ffinite-math-only build (its NaN guard and
# compensated sums need IEEE semantics) with a message saying why; the same file built without
# them compiled above.
foreach(src ${sources})
  if(src MATCHES "_test\\.c$")
    continue()
  endif()
  foreach(flag -ffast-math -ffinite-math-only)
    execute_process(COMMAND ${CC} -std=c99 -O2 ${flag} -fsyntax-only ${src}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(rc EQUAL 0)
      message(FATAL_ERROR "${CC} ${flag} compiled ${src}: the generated C must refuse fast-math builds")
    endif()
    if(NOT err MATCHES "needs IEEE floating point: build it without -ffast-math")
      message(FATAL_ERROR "${CC} ${flag} on ${src} failed without the fast-math message:\n${out}${err}")
    endif()
  endforeach()
  message(STATUS "${CC}: ${src} refuses -ffast-math and -ffinite-math-only")
endforeach()
