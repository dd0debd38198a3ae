# The WebAssembly build of the library (docs/web.md): configured by scripts/build-web with
# emscripten's toolchain file, over the same sources as the native build (the lists of src/*/sources.cmake:
# core + design + sim + io + spec + export; no CLI, no identify/FFTW). The top-level find_package chain does not work
# under emcmake (root-path mode, fmt's 64-bit version check, imported targets carrying
# /usr/include), so the header-only dependencies come from a staged folder (INSHAPE_WEB_ISYSTEM)
# and NLopt from the wasm build scripts/build-web makes (INSHAPE_WEB_NLOPT).
cmake_minimum_required(VERSION 3.25)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/../CMakeLists.txt top)
string(REGEX MATCH "project\\(inshape VERSION ([0-9.]+)" _ "${top}")
project(inshape_web VERSION ${CMAKE_MATCH_1} LANGUAGES C CXX)
if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "web/ is built with emscripten's toolchain file: scripts/build-web")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(INSHAPE_WEB_ISYSTEM "" CACHE PATH "staged headers: Eigen, unsupported, boost, nlohmann, fmt")
set(INSHAPE_WEB_NLOPT "" CACHE PATH "NLopt built for wasm32 (include/, lib/libnlopt.a)")
option(INSHAPE_WEB_TESTS "the library's gtest suite for node" ON)
set(src ${CMAKE_CURRENT_SOURCE_DIR}/../src)
set(PROJECT_VERSION_MAJOR ${inshape_web_VERSION_MAJOR})
set(PROJECT_VERSION_MINOR ${inshape_web_VERSION_MINOR})
set(PROJECT_VERSION_PATCH ${inshape_web_VERSION_PATCH})
set(PROJECT_VERSION ${inshape_web_VERSION})
configure_file(../cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/inshape/version.hpp @ONLY)

# -fwasm-exceptions at compile and link: without it the first throw aborts, and emscripten's
# JS-based exceptions make small calls ~15x slower. No -pthread (it breaks wasm exceptions in 3.1.6).
set(common_flags -fwasm-exceptions)
add_compile_options(${common_flags})
add_link_options(${common_flags})
# FMT_STATIC_THOUSANDS_SEPARATOR: fmt's locale-aware formatting ({:L}, which the library does not use)
# takes a fixed separator instead of std::locale, the last user of libc++'s locales in the module
# (28 kB of the gzipped wasm + js; docs/performance.md, "Web module size"). The C locale's grouping is
# none, so {:L} would print as natively.
add_compile_definitions(FMT_HEADER_ONLY=1 FMT_STATIC_THOUSANDS_SEPARATOR=0)

# The library's sources: the lists of the native build's folders (src/*/sources.cmake), so the web
# build compiles exactly the layers it needs (core + design + sim + io + spec + export; no identify/FFTW,
# no umbrella: the C API is not bound here).
foreach(layer core design sim io spec export)
  include(${src}/${layer}/sources.cmake)
endforeach()
# The C API (core's c_api.cpp) is not bound here; its functions are exported (default visibility),
# so the linker would keep them: leave it out.
list(FILTER inshape_core_sources EXCLUDE REGEX "/c_api\\.cpp$")
# The module reads no files (-sFILESYSTEM=0 below): it compiles src/io/shaper_file.cpp through
# no_file_system.cpp, whose reader of @FILE specs refuses at once, as opening would, without
# std::ifstream and std::filesystem, which pulled libc++'s streams and locales (~70 kB of code) into
# the module (docs/performance.md, "Web module size"). The gtest program compiles the file as it is.
list(FILTER inshape_io_sources EXCLUDE REGEX "/shaper_file\\.cpp$")
# The exporters print the real-time step's own text (src/core/step/), as in the native build
# (src/export/CMakeLists.txt): embedded, and translated to Structured Text by scripts/step_to_st.py.
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
find_program(INSHAPE_WEB_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
list(GET inshape_step_sources 0 step_state)
set(step_parts ${inshape_step_sources})  # the step's parts, in order, as src/export/CMakeLists.txt
list(REMOVE_AT step_parts 0)
string(REPLACE ";" "," step_parts "${step_parts}")  # one -D value: the parts, comma-separated
add_custom_command(OUTPUT ${generated}/step_text.inc
  COMMAND ${CMAKE_COMMAND} -DOUT=${generated}/step_text.inc -DSTATE=${step_state} -DSTEP=${step_parts}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/../cmake/embed_step.cmake
  DEPENDS ${inshape_step_sources} ${CMAKE_CURRENT_SOURCE_DIR}/../cmake/embed_step.cmake VERBATIM)
add_custom_command(OUTPUT ${generated}/step_st.inc
  COMMAND ${INSHAPE_WEB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/../scripts/step_to_st.py ${inshape_step_sources} -o ${generated}/step_st.inc
  DEPENDS ${inshape_step_sources} ${CMAKE_CURRENT_SOURCE_DIR}/../scripts/step_to_st.py VERBATIM)
add_library(inshape_wasm STATIC ${generated}/step_text.inc ${generated}/step_st.inc
  ${inshape_core_sources} ${inshape_design_sources} ${inshape_sim_sources} ${inshape_io_sources}
  ${inshape_spec_sources} ${inshape_export_sources})
target_include_directories(inshape_wasm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include ${CMAKE_CURRENT_BINARY_DIR}/include
                           PRIVATE ${src} ${generated})
target_include_directories(inshape_wasm SYSTEM PUBLIC ${INSHAPE_WEB_ISYSTEM} ${INSHAPE_WEB_NLOPT}/include)
# NLopt with SLSQP only (scripts/build-web step 1b, web/nlopt/slsqp_only.c): ~300 KB less wasm.
set(INSHAPE_WEB_NLOPT_LIBRARY ${INSHAPE_WEB_NLOPT}/lib/libnlopt-slsqp.a CACHE FILEPATH "the NLopt archive linked")
target_link_libraries(inshape_wasm PUBLIC ${INSHAPE_WEB_NLOPT_LIBRARY})
# Link-time optimization of the library and the module (docs/performance.md, "Web app on every
# screen": 25 kB less gzipped wasm at -Oz); the gtest program links the same bitcode.
option(INSHAPE_WEB_LTO "compile the library and the module with -flto" ON)
if(INSHAPE_WEB_LTO)
  target_compile_options(inshape_wasm PRIVATE -flto)
endif()
# The same warnings as the native build: wasm32's 32-bit size_t/long show up under -Wconversion.
target_compile_options(inshape_wasm PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# The module: embind bindings, MODULARIZE'd as createInshape() for node and the browser.
# -sFILESYSTEM=0: the module reads no files (a page has none; @FILE specs then fail with the library's
# "cannot read" message), and emscripten's file system is 13 kB of the gzipped JS (docs/performance.md).
set(module_link -sALLOW_MEMORY_GROWTH=1 -sMODULARIZE=1 -sEXPORT_NAME=createInshape -sENVIRONMENT=web,worker,node
    -sINITIAL_MEMORY=16777216 -sFILESYSTEM=0 --bind)
add_executable(inshape ${CMAKE_CURRENT_SOURCE_DIR}/bindings/bindings.cpp ${CMAKE_CURRENT_SOURCE_DIR}/no_file_system.cpp)
target_link_libraries(inshape PRIVATE inshape_wasm)
target_include_directories(inshape PRIVATE ${src})
target_compile_options(inshape PRIVATE -Wall -Wextra -Wconversion -Wno-sign-conversion)
target_link_options(inshape PRIVATE ${module_link})
if(INSHAPE_WEB_LTO)
  target_compile_options(inshape PRIVATE -flto)
  target_link_options(inshape PRIVATE -flto)
endif()
set_target_properties(inshape PROPERTIES SUFFIX ".js")

if(INSHAPE_WEB_TESTS)
  # The library's own gtest suite, one program run under node (GoogleTest from Debian's source
  # in /usr/src/googletest, compiled for wasm32 here).
  set(gtest_disable_pthreads ON CACHE BOOL "" FORCE)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${CMAKE_CURRENT_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  set(tests ${CMAKE_CURRENT_SOURCE_DIR}/../tests)
  set(INSHAPE_WEB_GTESTS mode shaper families analysis command filter designed_shapers trace_csv spec crane crane_stepper CACHE STRING
      "tests/test_NAME.cpp files in the wasm gtest program")
  set(test_sources)
  foreach(t ${INSHAPE_WEB_GTESTS})
    list(APPEND test_sources ${tests}/test_${t}.cpp)
  endforeach()
  add_executable(inshape_gtest ${test_sources} ${src}/io/shaper_file.cpp)
  target_link_libraries(inshape_gtest PRIVATE inshape_wasm gtest_main)
  target_include_directories(inshape_gtest PRIVATE ${tests} ${src})
  target_link_options(inshape_gtest PRIVATE -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=node -sNODERAWFS=1 -sEXIT_RUNTIME=1)
  set_target_properties(inshape_gtest PROPERTIES SUFFIX ".js")
endif()
