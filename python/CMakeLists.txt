# The Python module: build/python/inshape/ holds the native _inshape extension and the pure-Python
# package, so PYTHONPATH=build/python imports it from the build tree. Installed, the extensions find
# the libraries in the prefix's lib/ ($ORIGIN/../../..) or beside them ($ORIGIN: the wheel that
# `pip install .` builds carries them there, setup.py).
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_inshape NO_EXTRAS src/bindings.cpp)
target_link_libraries(_inshape PRIVATE inshape::inshape inshape::study)  # study: issue 23
set(INSHAPE_PY_DIR ${CMAKE_BINARY_DIR}/python/inshape)
set_target_properties(_inshape PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${INSHAPE_PY_DIR}
                      BUILD_RPATH "$<TARGET_FILE_DIR:inshape>" INSTALL_RPATH "$ORIGIN/../../..;$ORIGIN")
file(GLOB INSHAPE_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/inshape/*.py ${CMAKE_CURRENT_SOURCE_DIR}/inshape/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/inshape/py.typed)
add_custom_target(inshape_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${INSHAPE_PY_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${INSHAPE_PY_SOURCES} ${INSHAPE_PY_DIR}
  DEPENDS ${INSHAPE_PY_SOURCES} COMMENT "Python package into build/python")
add_dependencies(_inshape inshape_python_files)
set(INSHAPE_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/inshape" CACHE STRING "where cmake --install puts the Python package")
install(TARGETS _inshape LIBRARY DESTINATION ${INSHAPE_PYTHON_INSTALL_DIR})
install(FILES ${INSHAPE_PY_SOURCES} DESTINATION ${INSHAPE_PYTHON_INSTALL_DIR})

# Identification and recommendation (issue 13): its own extension, so FFTW stays out of _inshape.
pybind11_add_module(_identify NO_EXTRAS src/identify_bindings.cpp)
target_link_libraries(_identify PRIVATE inshape::identify)
set_target_properties(_identify PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${INSHAPE_PY_DIR}
                      BUILD_RPATH "$<TARGET_FILE_DIR:inshape>" INSTALL_RPATH "$ORIGIN/../../..;$ORIGIN")
add_dependencies(_identify inshape_python_files)
install(TARGETS _identify LIBRARY DESTINATION ${INSHAPE_PYTHON_INSTALL_DIR})
