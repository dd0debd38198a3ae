# The placement study (issue 23): virtual operators, trial metrics and paired statistics, on the
# library's filter and nonlinear crane. Its own target so the core stays free of it.
inshape_library(inshape_study study operator_model.cpp trial.cpp stats.cpp study.cpp json.cpp)
# inshape_library() names the caller's folder in its include paths; the headers are the project's.
target_include_directories(inshape_study
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(inshape_study PUBLIC inshape Threads::Threads PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
install(TARGETS inshape_study EXPORT inshapeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
