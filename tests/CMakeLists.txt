find_package(GTest REQUIRED)
include(GoogleTest)

function(inshape_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE inshape::inshape GTest::gtest_main inshape_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

inshape_test(test_mode)
inshape_test(test_shaper)
inshape_test(test_families)
inshape_test(test_analysis)
inshape_test(test_design)
inshape_test(test_command)
inshape_test(test_filter)
inshape_test(test_crane)
inshape_test(test_properties)
inshape_test(test_spec)

if(INSHAPE_BUILD_CLI)
  inshape_test(test_cli)
  target_link_libraries(test_cli PRIVATE inshape_cli_core)
  target_compile_definitions(test_cli PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_cli inshape_cli)
endif()

# The core library carries no solver, ODE or JSON code; the designer's library does (the check
# can fail).
add_test(NAME core_has_no_nlopt_boost COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:inshape_core>
         -P ${PROJECT_SOURCE_DIR}/tests/package/core_symbols.cmake)
add_test(NAME design_symbols_check_can_fail COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:inshape_design>
         -P ${PROJECT_SOURCE_DIR}/tests/package/core_symbols.cmake)
set_tests_properties(design_symbols_check_can_fail PROPERTIES WILL_FAIL TRUE)

# find_package(inshape) from an installed tree: install into the build dir, build a consumer.
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${CMAKE_BINARY_DIR}
                 -DPYTHON=${Python_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/tests/package/run.cmake)

if(INSHAPE_BUILD_PYTHON)
  # pytest (Debian python3-pytest) on the module in the build tree.
  add_test(NAME python_tests COMMAND ${Python_EXECUTABLE} -m pytest -q ${PROJECT_SOURCE_DIR}/tests/python -p no:cacheprovider)
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg" TIMEOUT 300)
endif()
