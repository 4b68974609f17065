# The Python package gmi (docs/python.md): the pybind11 extension _gmi (on gmi::interp: the
# runtime and the builder) and the package's Python modules, assembled in <build>/python/gmi so
# that PYTHONPATH=<build>/python imports it from the build tree. `cmake --install <build>
# --component python --prefix <venv>` installs it into a virtual environment (site-packages of
# the interpreter it was built for); a plain install leaves it out (EXCLUDE_FROM_ALL).
pybind11_add_module(gmi_python MODULE NO_EXTRAS _gmi.cpp)
target_link_libraries(gmi_python PRIVATE gmi::options gmi::interp)
# Only PyInit__gmi is exported: the static libraries' C++ and the standard library's templates
# (which its headers mark visible) stay inside the module, so it loads beside any other extension.
target_link_options(gmi_python PRIVATE -Wl,--exclude-libs,ALL
                    -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/_gmi.map)
set_target_properties(gmi_python PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/_gmi.map)
set(gmi_python_dir ${PROJECT_BINARY_DIR}/python/gmi)
set_target_properties(gmi_python PROPERTIES OUTPUT_NAME _gmi LIBRARY_OUTPUT_DIRECTORY ${gmi_python_dir}
                      UNITY_BUILD OFF GMI_SHARED_QHULL ON)

# The Python modules, copied beside the extension on every build that changes them.
set(gmi_python_sources __init__.py dask.py)
set(copied "")
foreach(f IN LISTS gmi_python_sources)
  add_custom_command(OUTPUT ${gmi_python_dir}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/gmi/${f}
                             ${gmi_python_dir}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gmi/${f} VERBATIM)
  list(APPEND copied ${gmi_python_dir}/${f})
endforeach()
add_custom_target(gmi_python_modules ALL DEPENDS ${copied})
add_dependencies(gmi_python gmi_python_modules)

set(GMI_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install --component python` puts the package gmi, relative to the prefix")
install(TARGETS gmi_python LIBRARY DESTINATION ${GMI_PYTHON_INSTALL_DIR}/gmi
        COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${copied} DESTINATION ${GMI_PYTHON_INSTALL_DIR}/gmi COMPONENT python EXCLUDE_FROM_ALL)
