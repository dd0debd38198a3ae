# Identification from recorded data and shaper recommendation (issue 13): its own library so the
# FFT dependency (FFTW, Debian libfftw3-dev) stays out of the other layers. It reads traces (io) and
# names its recommendations in the spec vocabulary (spec), so it links inshape::spec, not the umbrella.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

include(sources.cmake)
inshape_library(inshape_identify identify SHARED ${inshape_identify_sources})
target_link_libraries(inshape_identify PUBLIC inshape_spec PRIVATE PkgConfig::FFTW3 $<BUILD_INTERFACE:Eigen3::Eigen>)
# identify.hpp / recommend.hpp do not mark their API with INSHAPE_API: default visibility.
set_target_properties(inshape_identify PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF)

# The accuracy table of docs/identify.md (synthetic data, many seeds).
add_executable(inshape_identify_accuracy ${PROJECT_SOURCE_DIR}/scripts/identify_accuracy.cpp)
target_link_libraries(inshape_identify_accuracy PRIVATE inshape_identify inshape_warnings)
