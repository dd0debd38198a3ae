find_package(CLI11 REQUIRED)

# The subcommands as a library, so tests and fuzzers can reach the parsers without the binary.
add_library(inshape_cli_core STATIC parse.cpp common.cpp design.cpp analyze.cpp shape.cpp crane_options.cpp simulate.cpp sweep.cpp
            output.cpp)
target_include_directories(inshape_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${PROJECT_SOURCE_DIR}/src)  # core/detail/from_chars.hpp (header only)
target_link_libraries(inshape_cli_core PUBLIC inshape::inshape CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE inshape_warnings)

add_executable(inshape_cli main.cpp)
set_target_properties(inshape_cli PROPERTIES OUTPUT_NAME inshape INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(inshape_cli PRIVATE inshape_cli_core inshape_warnings)
# identify / recommend (issue 13): their own library (FFTW via inshape::identify, cairo for --plot).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
add_library(inshape_cli_identify STATIC identify.cpp recommend.cpp recommend_printer.cpp plot.cpp)
target_link_libraries(inshape_cli_identify PUBLIC inshape_cli_core inshape::identify PRIVATE PkgConfig::CAIRO PkgConfig::FONTCONFIG inshape_warnings)
target_link_libraries(inshape_cli PRIVATE inshape_cli_identify)

install(TARGETS inshape_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Issue 14: `inshape export`.
target_sources(inshape_cli_core PRIVATE export.cpp)

# Issue 23: `inshape study` (its --plot uses plot.cpp, in inshape_cli_identify).
target_sources(inshape_cli_identify PRIVATE study.cpp)
target_link_libraries(inshape_cli_identify PUBLIC inshape::study)
