# The numbered examples (examples/README.md): each NN_name.cpp beside its Python twin NN_name.py.
# The tests build and run both and check that they print the same numbers (tests/examples/check_pair.py).
set(INSHAPE_EXAMPLES 01_crane_shapers 02_shape_joystick 03_simulate_crane 04_identify_recording 05_export_c
    06_retune_hoisting)
foreach(example IN LISTS INSHAPE_EXAMPLES)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE inshape::inshape inshape_warnings)
endforeach()
target_link_libraries(04_identify_recording PRIVATE inshape::identify)

if(INSHAPE_BUILD_TESTS AND INSHAPE_BUILD_PYTHON)
  enable_testing()
  if(NOT Python3_EXECUTABLE)
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
  endif()
  foreach(example IN LISTS INSHAPE_EXAMPLES)
    set(example_args)
    if(example STREQUAL "04_identify_recording")
      set(example_args ${CMAKE_CURRENT_SOURCE_DIR}/data/sway_recording.csv)
    elseif(example STREQUAL "05_export_c")
      set(example_args ${CMAKE_CURRENT_BINARY_DIR}/export_out)
    endif()
    add_test(NAME example_${example}
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/examples/check_pair.py
                     $<TARGET_FILE:${example}> ${CMAKE_CURRENT_SOURCE_DIR}/${example}.py ${example_args}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(example_${example} PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
                         LABELS examples TIMEOUT 120)
  endforeach()
endif()
