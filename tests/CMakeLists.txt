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
inshape_test(test_operator_input)

# Long runs (issue: the operator filter on real operator input): random jogging in both directions,
# position against a reference built from the command alone. CI runs 1e7 samples; `make soak` 1e9.
add_executable(inshape_soak soak_filter.cpp)
target_link_libraries(inshape_soak PRIVATE inshape::inshape inshape_warnings)
target_include_directories(inshape_soak PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME soak_filter_1e7 COMMAND inshape_soak --samples 10000000 --seconds 300)

# The retune handoff under ThreadSanitizer: the filter's sources compiled with -fsanitize=thread into
# one small program (the rest of the suite is not), a planner thread retuning while the control
# thread updates. Skipped under other sanitizers (they do not combine with TSan).
if(NOT INSHAPE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_executable(test_filter_tsan filter_tsan.cpp ${PROJECT_SOURCE_DIR}/src/filter.cpp
                 ${PROJECT_SOURCE_DIR}/src/shaper.cpp ${PROJECT_SOURCE_DIR}/src/mode.cpp)
  target_include_directories(test_filter_tsan PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(test_filter_tsan PRIVATE -fsanitize=thread -O1 -g)
  target_link_options(test_filter_tsan PRIVATE -fsanitize=thread)
  target_link_libraries(test_filter_tsan PRIVATE Eigen3::Eigen fmt::fmt Threads::Threads)
  add_test(NAME filter_retune_tsan COMMAND test_filter_tsan)
  set_tests_properties(filter_retune_tsan PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")
endif()

if(INSHAPE_BUILD_CLI)
  inshape_test(test_cli)
  target_link_libraries(test_cli PRIVATE inshape_cli_core)
  target_compile_definitions(test_cli PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_cli inshape_cli)
  inshape_test(test_cli_shape)
  target_link_libraries(test_cli_shape PRIVATE fmt::fmt)
  target_compile_definitions(test_cli_shape PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_cli_shape inshape_cli)
endif()

# find_package(inshape) from an installed tree: install into the build dir, build a consumer.
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${CMAKE_BINARY_DIR}
                 -DPYTHON=${Python_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/tests/package/run.cmake)

if(INSHAPE_BUILD_PYTHON)
  # pytest (Debian python3-pytest) on the module in the build tree.
  add_test(NAME python_tests COMMAND ${Python_EXECUTABLE} -m pytest -q ${PROJECT_SOURCE_DIR}/tests/python -p no:cacheprovider)
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg" TIMEOUT 300)
endif()
