cmake_minimum_required(VERSION 3.25)
project(inshape VERSION 0.1.0 DESCRIPTION "Input shaping with Zero Overtravel shapers" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(INSHAPE_BUILD_CLI "Build the inshape command" ON)
option(INSHAPE_BUILD_TESTS "Build the tests" ON)
option(INSHAPE_BUILD_BENCH "Build the benchmarks" ON)
option(INSHAPE_BUILD_EXAMPLES "Build the examples" ON)
option(INSHAPE_BUILD_PYTHON "Build the Python module" ON)
option(INSHAPE_FUZZ "Build the libFuzzer targets (clang)" OFF)
set(INSHAPE_SANITIZE "" CACHE STRING "sanitizers for every target, e.g. address,undefined")
if(INSHAPE_SANITIZE)
  add_compile_options(-fsanitize=${INSHAPE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${INSHAPE_SANITIZE})
  # clang links a C program's sanitizer runtime without its C++ half, which our C++ libraries need
  # (the C API test is a C program linked against them).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_link_options("$<$<LINK_LANGUAGE:C>:-fsanitize-link-c++-runtime;-lstdc++>")
  endif()
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLoptCxx REQUIRED)   # cmake/FindNLoptCxx.cmake: Debian's libnlopt-cxx-dev
find_package(Boost 1.74 REQUIRED)  # headers only (Odeint)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings for our own targets only.
add_library(inshape_warnings INTERFACE)
target_compile_options(inshape_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)

# The library in layers, one folder of src/ per target (src/CMakeLists.txt lists them), so a
# controller links the real-time part without a solver:
#   inshape::core     src/core: mode, shaper, families (+ the ZV-ZO fit), analysis, spec registry,
#                     command, filter, the C API and the real-time step (src/core/step): the standard
#                     library and Eigen only (fmt compiled in header-only, no runtime dependency);
#                     builds static with -DBUILD_SHARED_LIBS=OFF
#   inshape::design   src/design: the certified designer, the named designs and JSON design specs (NLopt)
#   inshape::sim      src/sim: crane models and the paper's metrics (Boost.Odeint, headers only)
#   inshape::io       src/io: shaper files, report JSON and operator-trace CSV (nlohmann-json, headers only)
#   inshape::spec     src/spec: the full spec vocabulary (spec.hpp: families, named designs, @FILE)
#   inshape::export   src/export: the filter exporters (C, Structured Text, JSON)
#   inshape::identify src/identify: identification and recommendation (FFTW)
#   inshape::inshape  src/inshape: the umbrella, all of the above but identify, and the C API's whole vocabulary
# Symbols are hidden by default; the public API is marked INSHAPE_API (include/inshape/export.hpp).
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # static core can still go into the Python module

# The version, from project() above, for the headers and `inshape --version`.
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/inshape/version.hpp @ONLY)

# One library of the project (called from each folder of src/): public headers from include/,
# internal headers from src/ (src/core/detail/: internals core owns and the layers above share, header only).
function(inshape_library name export_name)
  add_library(${name} ${ARGN})
  add_library(inshape::${export_name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name} VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR} INSTALL_RPATH "$ORIGIN")
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:fmt::fmt-header-only> $<BUILD_INTERFACE:inshape_warnings>)
endfunction()

if(Python_EXECUTABLE AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE ${Python_EXECUTABLE})
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)  # scripts/step_to_st.py at build time (src/export)

add_subdirectory(src)
# Installed and exported (find_package(inshape COMPONENTS ...)); src/CMakeLists.txt sets the list.
set(INSHAPE_LIBRARIES inshape_core inshape_design inshape_sim inshape_io inshape_spec inshape_export inshape
    inshape_identify)

if(INSHAPE_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(INSHAPE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(INSHAPE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(INSHAPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(INSHAPE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(INSHAPE_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installation and the CMake package: find_package(inshape [COMPONENTS core design sim io spec export
# identify inshape]) -> inshape::core, ... and the umbrella inshape::inshape (cmake/inshapeConfig.cmake.in).
include(CMakePackageConfigHelpers)
install(TARGETS ${INSHAPE_LIBRARIES} EXPORT inshapeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/inshape ${CMAKE_CURRENT_BINARY_DIR}/include/inshape DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT inshapeTargets NAMESPACE inshape:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/inshape)
configure_package_config_file(cmake/inshapeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/inshapeConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/inshape)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/inshapeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/inshapeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/inshapeConfigVersion.cmake
              cmake/FindNLoptCxx.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/inshape)

# Regenerates the ZV-ZO curve fits (Table I): `make table1` at the top level.
add_executable(inshape_fit_zv_zo scripts/fit_zv_zo.cpp)
target_link_libraries(inshape_fit_zv_zo PRIVATE inshape::inshape Eigen3::Eigen fmt::fmt inshape_warnings)
# Regenerates the shipped solution maps (src/design/design_maps.inc): `make maps` at the top level.
add_executable(inshape_make_design_maps scripts/make_design_maps.cpp)
target_include_directories(inshape_make_design_maps PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(inshape_make_design_maps PRIVATE inshape::inshape fmt::fmt Threads::Threads inshape_warnings)
