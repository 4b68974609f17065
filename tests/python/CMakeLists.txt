# The Python package's tests (pytest, tests/python/test_*.py): one CTest entry, python.pytest, run
# by Debian's interpreter against the package in <build>/python. They use the 8-sample reaching
# model of tests/runtime (cli.runtime.build) and the gmi executable for the CLI's side, and build
# their own small models with gmi.build. The Dask test starts a LocalCluster of 2 worker processes.
add_test(NAME python.pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --durations=8 ${CMAKE_CURRENT_SOURCE_DIR}
                 --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp)
set_tests_properties(python.pytest PROPERTIES
  LABELS python
  FIXTURES_REQUIRED runtime_model
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GMI_EXE=$<TARGET_FILE:gmi>;GMI_MODEL=${PROJECT_BINARY_DIR}/tests/runtime/work/m.gmi;GMI_FAMILY=${PROJECT_BINARY_DIR}/tests/runtime/work/fam/reach.toml;GMI_SOURCE_DIR=${PROJECT_SOURCE_DIR};GMI_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared;PYTHONDONTWRITEBYTECODE=1")

# Installing into a virtual environment as docs/python.md says, and a plain install leaving the
# package out.
add_test(NAME python.install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPYTHON=${Python3_EXECUTABLE}
                 -DVENV=${CMAKE_CURRENT_BINARY_DIR}/venv
                 -DMODEL=${PROJECT_BINARY_DIR}/tests/runtime/work/m.gmi
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(python.install PROPERTIES LABELS python FIXTURES_REQUIRED runtime_model)
