cmake_minimum_required(VERSION 3.25)
# docs/python.md's venv install, as written there: a virtual environment on Debian's interpreter
# with its site packages (numpy, dask), `cmake --install <build> --component python --prefix
# <venv>`, then gmi imported by the venv's python from outside the build tree (no PYTHONPATH) and
# used on the model. -DBUILD_DIR=<build> -DPYTHON=<python3> -DVENV=<folder> -DMODEL=<model.gmi>
file(REMOVE_RECURSE ${VENV})
execute_process(COMMAND ${PYTHON} -m venv --system-site-packages --without-pip ${VENV}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "python3 -m venv failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --component python --prefix ${VENV}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install --component python failed (${rc}): ${out}${err}")
endif()
message(STATUS "${out}")
set(ENV{PYTHONPATH} "")
execute_process(COMMAND ${VENV}/bin/python -c
  "import sys, gmi; m = gmi.Model.load(sys.argv[1]); print(gmi.__file__); print(m.synthesize(m.lower).positions.shape)"
  ${MODEL} WORKING_DIRECTORY ${VENV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the venv's python could not use gmi (${rc}): ${out}${err}")
endif()
file(GLOB site LIST_DIRECTORIES true ${VENV}/lib/python3*/site-packages)
if(NOT out MATCHES "^${site}/gmi/__init__.py\n\\([0-9]+, [0-9]+, 3\\)\n$")
  message(FATAL_ERROR "gmi was not imported from the venv's site-packages (${site}): ${out}")
endif()
message(STATUS "the venv imports ${out}")
# A plain install (make install) leaves the package out.
file(REMOVE_RECURSE ${VENV}-plain)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${VENV}-plain
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
file(GLOB_RECURSE stray ${VENV}-plain/*_gmi*)
if(NOT rc EQUAL 0 OR stray)
  message(FATAL_ERROR "a plain install failed or installed the Python package: ${err} ${stray}")
endif()
file(REMOVE_RECURSE ${VENV} ${VENV}-plain)
