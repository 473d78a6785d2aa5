# The Python module's tests (label python), run with the interpreter it was built for:
#   python_pytest          the pytest suite (test_*.py), against the roam command of this build
#   python_quickstart      examples/python/quickstart.py, then check_png.py on its picture
#   python_install         the module installed into fresh venvs (cmake --install, pip) and imported
set(roam_python_env
    PYTHONPATH=${ROAM_PYTHON_BUILD_DIR} PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg CMAKE=${CMAKE_COMMAND}
    ROAM_CLI=$<TARGET_FILE:roam> ROAM_SOURCE_DIR=${PROJECT_SOURCE_DIR} ROAM_LASA_DIR=${ROAM_LASA_DIR}
    ROAM_DSOPT_DIR=${ROAM_DSOPT_DIR})

add_test(NAME python_pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                 --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest ${CMAKE_CURRENT_SOURCE_DIR})

set(quickstart_out ${CMAKE_CURRENT_BINARY_DIR}/quickstart)
add_test(NAME python_quickstart
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/quickstart.py --out ${quickstart_out})
add_test(NAME python_quickstart_png
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_png.py ${quickstart_out}/quickstart.png 64 0.05)
set_tests_properties(python_quickstart PROPERTIES FIXTURES_SETUP python_quickstart)
set_tests_properties(python_quickstart_png PROPERTIES FIXTURES_REQUIRED python_quickstart)

add_test(NAME python_install
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/venv_install.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install ${PROJECT_VERSION})

set_tests_properties(python_pytest python_quickstart python_quickstart_png python_install
                     PROPERTIES LABELS python ENVIRONMENT "${roam_python_env}")
