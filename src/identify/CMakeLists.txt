# Identification from recorded data and shaper recommendation (issue 13): its own library so the
# FFT dependency (FFTW, Debian libfftw3-dev) stays out of the core inshape library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

add_library(inshape_identify SHARED trace.cpp fft.cpp free_decay.cpp spectrum.cpp recommend.cpp klipper.cpp
            excitation.cpp klipper_psd.cpp)
add_library(inshape::identify ALIAS inshape_identify)
target_include_directories(inshape_identify PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(inshape_identify PUBLIC inshape::inshape
                      PRIVATE PkgConfig::FFTW3 Eigen3::Eigen fmt::fmt $<BUILD_INTERFACE:inshape_warnings>)
set_target_properties(inshape_identify PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF EXPORT_NAME identify VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR} INSTALL_RPATH "$ORIGIN")
install(TARGETS inshape_identify EXPORT inshapeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The accuracy table of docs/identify.md (synthetic data, many seeds).
add_executable(inshape_identify_accuracy ${PROJECT_SOURCE_DIR}/scripts/identify_accuracy.cpp)
target_link_libraries(inshape_identify_accuracy PRIVATE inshape_identify inshape_warnings)
