# `pip install .` as a user does it (README "The Python module"): a fresh virtual environment over
# Debian's Python (--system-site-packages: numpy), pip without build isolation and without an index
# (nothing downloaded), the native part taken from this build (INSHAPE_BUILD_DIR, setup.py), then
# `import inshape` from the environment with no PYTHONPATH: the installed module is the one imported
# (not the build tree's), its extensions load the libraries shipped beside them, and it computes.
set(dir ${BUILD}/pip-test)
file(REMOVE_RECURSE ${dir})
execute_process(COMMAND ${PYTHON} -m venv --system-site-packages ${dir}/venv RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "python3 -m venv failed: ${rc} (Debian python3-venv)")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH INSHAPE_BUILD_DIR=${BUILD} PIP_DISABLE_PIP_VERSION_CHECK=1
                        ${dir}/venv/bin/python -m pip install --quiet --no-build-isolation --no-index ${SOURCE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "pip install --no-build-isolation . failed: ${rc}\n${out}\n${err}")
endif()
set(check [=[
import os, sys
import inshape, inshape.identify
here = os.path.realpath(inshape.__file__)
assert here.startswith(os.path.realpath(sys.prefix)), f"imported {here}, not the venv's"
s = inshape.design("zv")
assert abs(s.times[1] - 0.5) < 1e-12 and abs(s.amplitudes[0] - 0.5) < 1e-12, (s.times, s.amplitudes)
zo = inshape.design("zv-zo")
assert abs(zo.amplitudes[0] - 0.8164) < 5e-5, zo.amplitudes  # seed eq 6, from the solver
print("imported", here, "zv-zo A1 =", zo.amplitudes[0])
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH ${dir}/venv/bin/python -c "${check}"
                WORKING_DIRECTORY ${dir} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "import inshape from the venv failed: ${rc}\n${out}\n${err}")
endif()
message(STATUS "${out}")
file(REMOVE_RECURSE ${dir})
