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

add_library(inshape SHARED
  src/mode.cpp
  src/shaper.cpp
  src/analysis.cpp
  src/families/positive.cpp
  src/families/negative.cpp
  src/families/registry.cpp
  src/command.cpp
  src/filter.cpp
  src/crane.cpp
  src/metrics.cpp
  src/design/problem.cpp
  src/design/designer.cpp
  src/design/spec_json.cpp
  src/families/zv_zo_fit.cpp
  src/registry.cpp
  src/design/named_registry.cpp
  src/io/shaper_file.cpp
  src/spec.cpp
)
add_library(inshape::inshape ALIAS inshape)
target_include_directories(inshape
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(inshape PRIVATE Eigen3::Eigen NLoptCxx::NLoptCxx Boost::headers fmt::fmt nlohmann_json::nlohmann_json Threads::Threads
                      $<BUILD_INTERFACE:inshape_warnings>)
target_compile_features(inshape PUBLIC cxx_std_20)
set_target_properties(inshape PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                      INSTALL_RPATH "$ORIGIN")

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

# Installation and the CMake package: find_package(inshape) -> inshape::inshape.
include(CMakePackageConfigHelpers)
install(TARGETS inshape EXPORT inshapeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/inshape DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT inshapeTargets NAMESPACE inshape:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/inshape)
configure_package_config_file(cmake/inshapeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/inshapeConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/inshape)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/inshapeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/inshapeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/inshapeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/inshape)

# Regenerates the ZV-ZO curve fits (Table I): `make table1` at the top level.
add_executable(inshape_fit_zv_zo scripts/fit_zv_zo.cpp)
target_link_libraries(inshape_fit_zv_zo PRIVATE inshape::inshape Eigen3::Eigen fmt::fmt inshape_warnings)
