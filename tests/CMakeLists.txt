find_package(GTest REQUIRED)
include(GoogleTest)

# Tests by layer: inshape_test(NAME [LAYER layer] [sources...]) links only that layer's library
# (core, design, sim, io, spec, export, identify; `none` for tests of the command that run its binary
# and use no library header; default: the umbrella), so a test that reaches above its layer does
# not link: the layers are enforced by the tests too. PROPERTIES: ctest properties of its tests.
function(inshape_test name)
  cmake_parse_arguments(T "" "LAYER" "PROPERTIES" ${ARGN})
  if(NOT T_LAYER)
    set(T_LAYER inshape)
  endif()
  add_executable(${name} ${name}.cpp ${T_UNPARSED_ARGUMENTS})
  if(NOT T_LAYER STREQUAL "none")
    target_link_libraries(${name} PRIVATE inshape::${T_LAYER})
  endif()
  target_link_libraries(${name} PRIVATE GTest::gtest_main inshape_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(T_PROPERTIES)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${T_PROPERTIES})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# inshape::core: the real-time part alone (no NLopt, Boost or JSON).
inshape_test(test_mode LAYER core)
inshape_test(test_shaper LAYER core)
inshape_test(test_families LAYER core)
inshape_test(test_analysis LAYER core)
inshape_test(test_command LAYER core)
inshape_test(test_filter LAYER core)
inshape_test(test_operator_input LAYER core)
# inshape::design: the designer, and the core's shaping with designed shapers.
inshape_test(test_design LAYER design)
inshape_test(test_designed_shapers LAYER design)
inshape_test(test_properties LAYER design)
# The maneuver campaign (1e5 sequences, ~25 s of CPU) runs on every core: ctest reserves 2 for it.
inshape_test(test_maneuvers LAYER design PROPERTIES PROCESSORS 2 TIMEOUT 300)
target_link_libraries(test_maneuvers PRIVATE Threads::Threads)
# The last resort's hold, shaped (isf_hold_pulse): residual sway and the predicted stop.
inshape_test(test_shaped_hold LAYER design)
# The guard's blocks against a dense array: the step's own text (internal), core alone.
inshape_test(test_step_blocks LAYER core)
target_include_directories(test_step_blocks PRIVATE ${PROJECT_SOURCE_DIR}/src)
# inshape::sim; test_crane sweeps spec strings (sweep_case), the spec layer.
inshape_test(test_crane_stepper LAYER sim)
inshape_test(test_crane LAYER spec)
# inshape::io: the CSV readers.
inshape_test(test_trace_csv LAYER io)

# Long runs (issue: the operator filter on real operator input): random jogging in both directions,
# position against a reference built from the command alone. CI runs 1e7 samples; `make soak` 1e9.
add_executable(inshape_soak soak_filter.cpp)
target_link_libraries(inshape_soak PRIVATE inshape::core inshape_warnings)
target_include_directories(inshape_soak PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME soak_filter_1e7 COMMAND inshape_soak --samples 10000000 --seconds 300)
# The property tests at scale (issue 11, docs/reliability.md): `make soak` runs 1e6 random modes x
# every family and the named designs; CI a small count.
add_executable(inshape_soak_properties soak_properties.cpp)
target_link_libraries(inshape_soak_properties PRIVATE inshape::design inshape_warnings)
add_test(NAME soak_properties_small COMMAND inshape_soak_properties --modes 2000 --designs 2 --seconds 300)

# The retune handoff under ThreadSanitizer: the filter's sources compiled with -fsanitize=thread into
# one small program (the rest of the suite is not), a planner thread retuning while the control
# thread updates. Skipped under other sanitizers (they do not combine with TSan).
if(NOT INSHAPE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_executable(test_filter_tsan filter_tsan.cpp ${PROJECT_SOURCE_DIR}/src/core/filter.cpp
                 ${PROJECT_SOURCE_DIR}/src/core/shaper.cpp ${PROJECT_SOURCE_DIR}/src/core/mode.cpp)
  target_include_directories(test_filter_tsan PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(test_filter_tsan PRIVATE -fsanitize=thread -O1 -g)
  target_link_options(test_filter_tsan PRIVATE -fsanitize=thread)
  target_link_libraries(test_filter_tsan PRIVATE Eigen3::Eigen fmt::fmt Threads::Threads)
  add_test(NAME filter_retune_tsan COMMAND test_filter_tsan)
  set_tests_properties(filter_retune_tsan PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")
endif()
inshape_test(test_design_maps LAYER design)
target_include_directories(test_design_maps PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the map data (internal)
target_link_libraries(test_design_maps PRIVATE fmt::fmt)
target_compile_definitions(test_design_maps PRIVATE INSHAPE_ANCHORS_CSV="${PROJECT_SOURCE_DIR}/scripts/design_map_anchors.csv"
                                                   INSHAPE_MULTISTART_CSV="${PROJECT_SOURCE_DIR}/bench/design_grid_multistart.csv")
inshape_test(test_spec LAYER spec)
# Issue 26: errors as data, the filter configuration's one schema (the exporters and identify too).
inshape_test(test_filter_config)
target_link_libraries(test_filter_config PRIVATE inshape::identify)

if(INSHAPE_BUILD_CLI)
  # The command's tests: the CLI layer (inshape_cli_core), or no library when they only run the binary.
  inshape_test(test_cli LAYER none)
  target_link_libraries(test_cli PRIVATE inshape_cli_core)
  target_compile_definitions(test_cli PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_cli inshape_cli)
  inshape_test(test_cli_shape LAYER spec)
  target_link_libraries(test_cli_shape PRIVATE fmt::fmt)
  target_compile_definitions(test_cli_shape PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_cli_shape inshape_cli)
  inshape_test(test_cli_errors LAYER none)
  target_link_libraries(test_cli_errors PRIVATE inshape_cli_core)  # the CLI's table of option names
  target_compile_definitions(test_cli_errors PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_cli_errors inshape_cli)
  inshape_test(test_cli_progress LAYER none)
  target_compile_definitions(test_cli_progress PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_cli_progress inshape_cli)
  # Issue 27: every write through one helper, bounded inputs and designs.
  inshape_test(test_cli_writes LAYER none)
  target_compile_definitions(test_cli_writes PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_cli_writes inshape_cli)
endif()

# The core library carries no solver, ODE or JSON code; the designer's library does (the check
# can fail).
add_test(NAME core_has_no_nlopt_boost COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:inshape_core>
         -P ${PROJECT_SOURCE_DIR}/tests/package/core_symbols.cmake)
add_test(NAME design_symbols_check_can_fail COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:inshape_design>
         -P ${PROJECT_SOURCE_DIR}/tests/package/core_symbols.cmake)
set_tests_properties(design_symbols_check_can_fail PROPERTIES WILL_FAIL TRUE)
# No file in src/ over 600 lines (issue 26), and the check can fail (src/ has files over 100).
add_test(NAME source_files_at_most_600_lines COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/src -DLIMIT=600
         -P ${PROJECT_SOURCE_DIR}/tests/package/source_lines.cmake)
add_test(NAME source_lines_check_can_fail COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/src -DLIMIT=100
         -P ${PROJECT_SOURCE_DIR}/tests/package/source_lines.cmake)
set_tests_properties(source_lines_check_can_fail PROPERTIES WILL_FAIL TRUE)

# find_package(inshape) from an installed tree: install into the build dir, build a consumer.
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${CMAKE_BINARY_DIR}
                 -DPYTHON=${Python_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/tests/package/run.cmake)

if(INSHAPE_BUILD_PYTHON)
  # pytest (Debian python3-pytest) on the module in the build tree.
  add_test(NAME python_tests COMMAND ${Python_EXECUTABLE} -m pytest -q ${PROJECT_SOURCE_DIR}/tests/python -p no:cacheprovider)
  # The C API / export tests (test_ctypes.py, test_export_st.py) find the library and the CLI here.
  set(inshape_cli_env "")
  if(INSHAPE_BUILD_CLI)
    set(inshape_cli_env ";INSHAPE_CLI=$<TARGET_FILE:inshape_cli>")
  endif()
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg;INSHAPE_C_LIBRARY=$<TARGET_FILE:inshape>${inshape_cli_env}" TIMEOUT 300)
  # `pip install .` into a fresh venv, then `import inshape` without PYTHONPATH (tests/package/pip_install.cmake).
  add_test(NAME python_pip_install
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${CMAKE_BINARY_DIR}
                   -DPYTHON=${Python_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/tests/package/pip_install.cmake)
  set_tests_properties(python_pip_install PROPERTIES TIMEOUT 300)
endif()

# ---- issue 14: the C API from C, and `inshape export` -------------------------------------------
enable_language(C)
# The C API from a strict C99 program.
add_executable(test_c_api test_c_api.c)
set_target_properties(test_c_api PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF LINKER_LANGUAGE C)
target_compile_options(test_c_api PRIVATE -Wall -Wextra -Werror -pedantic)
target_include_directories(test_c_api PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(test_c_api PRIVATE inshape m)
add_test(NAME c_api COMMAND test_c_api)
# The same program against inshape::core alone: the C API's filter part needs no NLopt.
add_executable(test_c_api_core test_c_api.c)
set_target_properties(test_c_api_core PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(test_c_api_core PRIVATE -Wall -Wextra -Werror -pedantic)
target_compile_definitions(test_c_api_core PRIVATE INSHAPE_CORE_ONLY)
target_include_directories(test_c_api_core PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(test_c_api_core PRIVATE inshape_core m)
add_test(NAME c_api_core COMMAND test_c_api_core)

if(INSHAPE_BUILD_CLI)
  # `inshape export --format c` for a few configurations, at build time; the generated C is compiled
  # with the strict flags and linked into test_export_c, which compares it with the C++ filter.
  # Keep the cases in sync with kCases in test_export_c.cpp.
  set(INSHAPE_EXPORT_DIR ${CMAKE_CURRENT_BINARY_DIR}/export_c)
  set(INSHAPE_EXPORT_SOURCES "")
  function(inshape_export_case name)
    set(dir ${INSHAPE_EXPORT_DIR})
    add_custom_command(OUTPUT ${dir}/${name}.c ${dir}/${name}.h ${dir}/${name}_test.c
                       COMMAND inshape_cli export --format c --name ${name} --output ${dir} ${ARGN}
                       DEPENDS inshape_cli VERBATIM)
    set(INSHAPE_EXPORT_SOURCES ${INSHAPE_EXPORT_SOURCES} ${dir}/${name}.c PARENT_SCOPE)
    # The exported test bench (golden vectors from the C++ filter), built and run as a user would.
    add_executable(${name}_bench ${dir}/${name}.c ${dir}/${name}_test.c)
    set_target_properties(${name}_bench PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_compile_options(${name}_bench PRIVATE -Wall -Wextra -Werror -pedantic -O2)
    target_link_libraries(${name}_bench PRIVATE m)
    add_test(NAME export_bench_${name} COMMAND ${name}_bench)
  endfunction()
  inshape_export_case(exp_zv_zvzo --accel-shaper zv --decel-shaper zv-zo --frequency 0.5 --damping 0.02 --sample-time 0.002)
  inshape_export_case(exp_ei_single --accel-shaper ei --decel-shaper same --frequency 0.8 --sample-time 0.004)
  inshape_export_case(exp_zvd_estop --accel-shaper zvd --estop --cable-length 5 --sample-time 0.005)
  inshape_export_case(exp_paper --accel-shaper zv --decel-shaper zv-zo --policy paper --frequency 1.2 --sample-time 0.001)
  inshape_export_case(exp_window --accel-shaper zvd --decel-shaper zv-zo --frequency 0.3 --damping 0.1 --sample-time 0.01
                      --jitter-window 0.5 --dip-return-fraction 0.4)
  # Drive limits (clamping) and hoisting (run-time retuning over a range).
  inshape_export_case(exp_clamp --accel-shaper zv --decel-shaper zv-zo --frequency 0.5 --sample-time 0.004
                      --max-velocity 0.8 --max-acceleration 0.6 --clamp)
  inshape_export_case(exp_hoist --accel-shaper zv --decel-shaper zv-zo --cable-length 5 --cable-length-range 2:12
                      --sample-time 0.004)
  inshape_export_case(exp_hoist_estop --accel-shaper zvd --estop --frequency 0.4 --damping 0.05
                      --frequency-range 0.25:0.7 --sample-time 0.005 --max-velocity 0.9 --max-acceleration 0.8 --clamp)
  inshape_export_case(exp_hoist_single --accel-shaper ei --decel-shaper same --cable-length 3 --cable-length-range 1.5:8 --damping 0.02
                      --sample-time 0.01)
  inshape_export_case(exp_hoist_paper --accel-shaper zvd --decel-shaper zv-zo --policy paper --frequency 0.5
                      --damping 0.1 --frequency-range 0.3:1 --sample-time 0.002)
  add_library(inshape_export_c STATIC ${INSHAPE_EXPORT_SOURCES})
  set_target_properties(inshape_export_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(inshape_export_c PRIVATE -Wall -Wextra -Werror -pedantic -O2)
  target_include_directories(inshape_export_c PUBLIC ${INSHAPE_EXPORT_DIR})
  inshape_test(test_export_c LAYER export)
  target_link_libraries(test_export_c PRIVATE inshape_export_c m)
  # The same comparison with the generated C compiled by clang (when installed).
  find_program(INSHAPE_CLANG clang)
  if(INSHAPE_CLANG AND NOT INSHAPE_SANITIZE)
    set(clang_objects "")
    foreach(src ${INSHAPE_EXPORT_SOURCES})
      get_filename_component(stem ${src} NAME_WE)
      set(obj ${INSHAPE_EXPORT_DIR}/${stem}.clang.o)
      add_custom_command(OUTPUT ${obj}
                         COMMAND ${INSHAPE_CLANG} -std=c99 -Wall -Wextra -Werror -pedantic -O2 -c ${src} -o ${obj}
                         DEPENDS ${src} VERBATIM)
      list(APPEND clang_objects ${obj})
    endforeach()
    add_executable(test_export_c_clang test_export_c.cpp ${clang_objects})
    target_link_libraries(test_export_c_clang PRIVATE inshape::export GTest::gtest_main inshape_warnings m)
    target_include_directories(test_export_c_clang PRIVATE ${INSHAPE_EXPORT_DIR})
    target_compile_definitions(test_export_c_clang PRIVATE INSHAPE_GENERATED_BY_CLANG)
    gtest_discover_tests(test_export_c_clang TEST_PREFIX "clang." DISCOVERY_TIMEOUT 60)
  endif()
  # The same files through the C compilers directly (gcc, and clang when installed).
  # (deduplicated: a build whose C compiler is clang would name the same test twice)
  set(strict_compilers ${CMAKE_C_COMPILER} ${INSHAPE_CLANG})
  set(strict_names "")
  foreach(cc ${strict_compilers})
    get_filename_component(cc_name ${cc} NAME)
    if(cc_name IN_LIST strict_names)
      continue()
    endif()
    list(APPEND strict_names ${cc_name})
    add_test(NAME export_c_strict_${cc_name}
             COMMAND ${CMAKE_COMMAND} -DCC=${cc} -DDIR=${INSHAPE_EXPORT_DIR} -P ${PROJECT_SOURCE_DIR}/tests/export_compile.cmake)
  endforeach()
  # `inshape export --format c --precision float` (issue 22): each configuration exported once per
  # compiler and optimization (the names differ), built with the strict flags by gcc and clang (when
  # installed) at -O0 and -O2, and run against the C++ filter by test_export_float.
  set(INSHAPE_FLOAT_DIR ${CMAKE_CURRENT_BINARY_DIR}/export_float)
  set(INSHAPE_FLOAT_OBJECTS "")
  set(INSHAPE_FLOAT_HEADERS "")
  set(float_compilers "gcc|${CMAKE_C_COMPILER}")
  if(INSHAPE_CLANG AND NOT INSHAPE_SANITIZE)
    list(APPEND float_compilers "clang|${INSHAPE_CLANG}")
  endif()
  function(inshape_float_case base)
    set(objects ${INSHAPE_FLOAT_OBJECTS})
    set(headers ${INSHAPE_FLOAT_HEADERS})
    foreach(entry ${float_compilers})
      string(REPLACE "|" ";" entry "${entry}")
      list(GET entry 0 cc_id)
      list(GET entry 1 cc)
      foreach(opt O0 O2)
        set(name ${base}_${cc_id}_${opt})
        add_custom_command(OUTPUT ${INSHAPE_FLOAT_DIR}/${name}.c ${INSHAPE_FLOAT_DIR}/${name}.h
                           COMMAND inshape_cli export --format c --precision float --name ${name}
                                   --output ${INSHAPE_FLOAT_DIR} ${ARGN}
                           DEPENDS inshape_cli VERBATIM)
        add_custom_command(OUTPUT ${INSHAPE_FLOAT_DIR}/${name}.o
                           COMMAND ${cc} -std=c99 -Wall -Wextra -Werror -pedantic -ffp-contract=off -${opt}
                                   -c ${INSHAPE_FLOAT_DIR}/${name}.c -o ${INSHAPE_FLOAT_DIR}/${name}.o
                           DEPENDS ${INSHAPE_FLOAT_DIR}/${name}.c VERBATIM)
        list(APPEND objects ${INSHAPE_FLOAT_DIR}/${name}.o)
        list(APPEND headers ${name}.h)
      endforeach()
    endforeach()
    set(INSHAPE_FLOAT_OBJECTS ${objects} PARENT_SCOPE)
    set(INSHAPE_FLOAT_HEADERS ${headers} PARENT_SCOPE)
  endfunction()
  inshape_float_case(flt_zvzo --accel-shaper zv --decel-shaper zv-zo --cable-length 5 --sample-time 0.001)
  inshape_float_case(flt_estop --accel-shaper zv --estop --cable-length 5 --sample-time 0.01)
  inshape_float_case(flt_clamp --accel-shaper zv --decel-shaper zv-zo --cable-length 5 --sample-time 0.01
                     --max-velocity 0.8 --max-acceleration 0.6 --clamp)
  inshape_float_case(flt_hoist --accel-shaper zv --decel-shaper zv-zo --cable-length 5 --cable-length-range 2:12
                     --sample-time 0.004)
  set(flt_all "")
  foreach(h ${INSHAPE_FLOAT_HEADERS})
    string(APPEND flt_all "#include \"${h}\"\n")
  endforeach()
  file(GENERATE OUTPUT ${INSHAPE_FLOAT_DIR}/flt_all.h CONTENT "${flt_all}")
  inshape_test(test_export_float LAYER export ${INSHAPE_FLOAT_OBJECTS})
  target_include_directories(test_export_float PRIVATE ${INSHAPE_FLOAT_DIR})
  target_link_libraries(test_export_float PRIVATE m)
  target_compile_definitions(test_export_float PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_export_float inshape_cli)
  if(NOT (INSHAPE_CLANG AND NOT INSHAPE_SANITIZE))
    target_compile_definitions(test_export_float PRIVATE INSHAPE_FLOAT_NO_CLANG)
  endif()
  # The float export's drift over 1e9 samples (`make float-drift`; minutes, not a test).
  add_executable(float_drift float_drift.cpp ${INSHAPE_FLOAT_OBJECTS})
  target_link_libraries(float_drift PRIVATE inshape::export inshape_warnings m)
  target_include_directories(float_drift PRIVATE ${INSHAPE_FLOAT_DIR} ${PROJECT_SOURCE_DIR}/tests)
  # `inshape export` options and errors; ST/XML/JSON output (golden file, ST subset checker).
  inshape_test(test_export LAYER export)
  target_link_libraries(test_export PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(test_export PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>"
                             INSHAPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_export inshape_cli)
  # The exported header's cost model (issue 22): its loop counts against the step's own code.
  inshape_test(test_cost_model LAYER export)
  target_include_directories(test_cost_model PRIVATE ${PROJECT_SOURCE_DIR}/src)
endif()

# Identification and recommendation (issue 13).
inshape_test(test_identify LAYER identify)
if(INSHAPE_BUILD_CLI)
  inshape_test(test_cli_identify LAYER none)
  target_compile_definitions(test_cli_identify PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_cli_identify inshape_cli)
  # Issue 24: Klipper's files and Klipper's metric (klipper_reference.hpp reimplements its algorithm).
  # Not inshape_test(): its tests are named recommend.KlipperRecommend.* so `ctest -R recommend` runs them.
  add_executable(test_klipper_recommend test_klipper_recommend.cpp)
  target_link_libraries(test_klipper_recommend PRIVATE inshape::identify GTest::gtest_main inshape_warnings)
  target_include_directories(test_klipper_recommend PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(test_klipper_recommend DISCOVERY_TIMEOUT 60 TEST_PREFIX "recommend.")
  target_link_libraries(test_klipper_recommend PRIVATE inshape::identify nlohmann_json::nlohmann_json)
  target_compile_definitions(test_klipper_recommend PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_klipper_recommend inshape_cli)
endif()
if(INSHAPE_BUILD_CLI AND INSHAPE_BUILD_PYTHON)
  # identify against SciPy (welch, curve_fit): an independent check of the numbers; and the Python API.
  add_test(NAME identify_scipy COMMAND ${Python_EXECUTABLE} -m pytest -q ${PROJECT_SOURCE_DIR}/tests/python_identify -p no:cacheprovider)
  set_tests_properties(identify_scipy PROPERTIES ENVIRONMENT "INSHAPE_CLI=$<TARGET_FILE:inshape_cli>;PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg" TIMEOUT 120)
endif()

# Issue 23: the placement study (library and `inshape study`).
if(INSHAPE_BUILD_CLI)
  inshape_test(test_study)
  target_link_libraries(test_study PRIVATE inshape::study nlohmann_json::nlohmann_json)
  target_compile_definitions(test_study PRIVATE INSHAPE_CLI="$<TARGET_FILE:inshape_cli>")
  add_dependencies(test_study inshape_cli)
endif()
