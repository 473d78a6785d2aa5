# roam_python: the Python package `roam` — the compiled module roam._roam (src/: two
# translation units on the host libraries and the core, nothing computed twice) and the Python
# half (roam/: the public names, docstrings, type stubs, matplotlib plots). Built into
# <build>/python/roam, importable with PYTHONPATH=<build>/python; installed with
# `cmake --install <build> --component python --prefix <venv or prefix>` into
# ROAM_PYTHON_INSTALL_DIR, or by `pip install --no-build-isolation host_tools/python`
# (setup.py, which drives this same build). See cmake/RoamPython.cmake for when it is built.
find_package(Threads REQUIRED)

set(ROAM_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
set(ROAM_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the roam package, relative to the prefix (a venv's layout)")

pybind11_add_module(roam_python MODULE NO_EXTRAS src/module.cpp src/model.cpp)
set_target_properties(roam_python PROPERTIES OUTPUT_NAME _roam
                      LIBRARY_OUTPUT_DIRECTORY ${ROAM_PYTHON_BUILD_DIR}/roam)
target_link_libraries(roam_python PRIVATE roam::schema roam::demonstrations roam::learning roam::plot
                                          roam::codegen Threads::Threads roam_warnings)
target_compile_definitions(roam_python PRIVATE ROAM_VERSION="${PROJECT_VERSION}")
# The static host libraries end up in a shared object: position-independent code.
set_target_properties(roam_schema roam_demonstrations roam_learning roam_plot roam_codegen
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The Python half, copied next to the extension so that the build tree is a package.
set(roam_python_files __init__.py __init__.pyi _roam.pyi lasa.py lasa.pyi metrics.py metrics.pyi
                      plot.py plot.pyi py.typed)
set(copied "")
foreach(file IN LISTS roam_python_files)
  add_custom_command(OUTPUT ${ROAM_PYTHON_BUILD_DIR}/roam/${file}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/roam/${file}
                             ${ROAM_PYTHON_BUILD_DIR}/roam/${file}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/roam/${file})
  list(APPEND copied ${ROAM_PYTHON_BUILD_DIR}/roam/${file})
  list(APPEND installed ${CMAKE_CURRENT_SOURCE_DIR}/roam/${file})
endforeach()
add_custom_target(roam_python_files DEPENDS ${copied})
add_dependencies(roam_python roam_python_files)

install(TARGETS roam_python LIBRARY DESTINATION ${ROAM_PYTHON_INSTALL_DIR}/roam COMPONENT python)
install(FILES ${installed} DESTINATION ${ROAM_PYTHON_INSTALL_DIR}/roam COMPONENT python)
