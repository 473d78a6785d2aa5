# ROAM_PYTHON: the Python module `roam` (host_tools/python/, pybind11). On by default where an
# interpreter that imports numpy, its headers (Development.Module) and pybind11 are found, and
# off in sanitizer and fuzz builds: a sanitized extension needs the ASan runtime preloaded into
# the interpreter, which the sanitize tier does not do (README, "Python").
#
# The interpreter: Python3_EXECUTABLE if given, else the first of PATH's python3 and
# /usr/bin/python3 that imports numpy (an interpreter first on PATH, e.g. a pyenv one, often
# lacks Debian's python3-numpy). The tests run with the same interpreter.
set(_roam_python_default OFF)
set(_roam_python_why "")
if(NOT ROAM_BUILD_TOOLS)
  set(_roam_python_why "the host tools are off (ROAM_BUILD_TOOLS)")
elseif(ROAM_SANITIZE OR ROAM_FUZZ)
  set(_roam_python_why "sanitizer and fuzz builds leave the extension out")
else()
  if(NOT DEFINED Python3_EXECUTABLE)
    find_program(_roam_path_python3 NAMES python3 NO_CACHE)
    foreach(candidate IN ITEMS ${_roam_path_python3} /usr/bin/python3)
      if(EXISTS "${candidate}")
        execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE _roam_numpy_rc
                        OUTPUT_QUIET ERROR_QUIET)
        if(_roam_numpy_rc EQUAL 0)
          set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "The Python interpreter of the roam module")
          break()
        endif()
      endif()
    endforeach()
  endif()
  if(DEFINED Python3_EXECUTABLE)
    find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
  endif()
  if(Python3_FOUND)
    execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import numpy" RESULT_VARIABLE _roam_numpy_rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(_roam_numpy_rc EQUAL 0)
      find_package(pybind11 2.6 CONFIG QUIET)
    else()
      set(Python3_FOUND FALSE)  # its interpreter has no numpy: the module could not be used
    endif()
  endif()
  if(NOT Python3_FOUND)
    set(_roam_python_why "no python3 with numpy and its headers (Debian: python3-dev python3-numpy)")
  elseif(NOT pybind11_FOUND)
    set(_roam_python_why "pybind11 not found (Debian: pybind11-dev)")
  else()
    set(_roam_python_default ON)
  endif()
endif()

option(ROAM_PYTHON "Build the Python module roam (pybind11)" ${_roam_python_default})
if(ROAM_PYTHON AND NOT _roam_python_default)
  message(FATAL_ERROR "ROAM_PYTHON is ON but cannot be built: ${_roam_python_why}")
endif()
if(ROAM_PYTHON)
  message(STATUS "roam: Python module on (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
elseif(_roam_python_why)
  message(STATUS "roam: Python module off: ${_roam_python_why}")
endif()
