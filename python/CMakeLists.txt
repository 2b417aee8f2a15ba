# The Python package `whirlbench` (pybind11 bindings over whirlbench::core and whirlbench::engines,
# no second implementation). Built for Debian's interpreter /usr/bin/python3 with Debian's pybind11
# and numpy; switched off, with a message, when either is missing (never a broken build).
#
# Build tree: ${CMAKE_BINARY_DIR}/python/whirlbench is the importable package (the compiled _core
# extension beside the pure-Python files), so PYTHONPATH=${CMAKE_BINARY_DIR}/python imports it.
# Install: `cmake --install` puts the package into the interpreter's dist-packages under
# CMAKE_INSTALL_PREFIX (/usr/local/lib/python3.X/dist-packages for the default prefix).

set(WHIRLBENCH_DEBIAN_PYTHON "/usr/bin/python3")
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS "${WHIRLBENCH_DEBIAN_PYTHON}")
  set(Python3_EXECUTABLE "${WHIRLBENCH_DEBIAN_PYTHON}" CACHE FILEPATH
      "Python interpreter the whirlbench module is built for (default: Debian's /usr/bin/python3)")
endif()

# Sanitizer builds cannot load an extension into an uninstrumented interpreter.
set(_whirlbench_python_default ON)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(_whirlbench_python_default OFF)
endif()
option(WHIRLBENCH_BUILD_PYTHON "Build the whirlbench Python module (pybind11)"
       ${_whirlbench_python_default})
if(NOT WHIRLBENCH_BUILD_PYTHON)
  message(STATUS "whirlbench: Python module off (WHIRLBENCH_BUILD_PYTHON=OFF)")
  return()
endif()

if(DEFINED Python3_EXECUTABLE AND NOT Python3_EXECUTABLE STREQUAL WHIRLBENCH_DEBIAN_PYTHON)
  message(WARNING "whirlbench: building the Python module for ${Python3_EXECUTABLE}, not Debian's "
                  "${WHIRLBENCH_DEBIAN_PYTHON}: its numpy/pybind11 must match, and the tests run "
                  "with this interpreter")
endif()

find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(NOT Python3_FOUND OR NOT Python3_Development.Module_FOUND OR NOT Python3_NumPy_FOUND)
  message(STATUS "whirlbench: Python module off: Python 3 development files or numpy not found "
                 "for ${Python3_EXECUTABLE} (Debian: python3-dev python3-numpy)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "whirlbench: Python module off: pybind11 not found (Debian: pybind11-dev)")
  return()
endif()
message(STATUS "whirlbench: Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
               "pybind11 ${pybind11_VERSION}, numpy ${Python3_NumPy_VERSION})")

set(WHIRLBENCH_PYTHON_PACKAGE_DIR "${CMAKE_BINARY_DIR}/python/whirlbench")

pybind11_add_module(whirlbench_python MODULE
  src/module.cpp
  src/closed_forms.cpp
  src/simulate.cpp
  src/engines.cpp
)
target_link_libraries(whirlbench_python PRIVATE whirlbench::core)
if(TARGET whirlbench::engines)
  target_link_libraries(whirlbench_python PRIVATE whirlbench::engines)
  target_compile_definitions(whirlbench_python PRIVATE WHIRLBENCH_PYTHON_HAVE_ENGINES=1)
endif()
target_include_directories(whirlbench_python PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
set_target_properties(whirlbench_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${WHIRLBENCH_PYTHON_PACKAGE_DIR}")
whirlbench_set_warnings(whirlbench_python)

# The pure-Python part of the package, copied beside the extension (re-copied when edited).
file(GLOB WHIRLBENCH_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/whirlbench/*.py")
foreach(src ${WHIRLBENCH_PYTHON_SOURCES})
  get_filename_component(name "${src}" NAME)
  configure_file("${src}" "${WHIRLBENCH_PYTHON_PACKAGE_DIR}/${name}" COPYONLY)
endforeach()

# Where the `whirlbench` executable is (experiments run through it): the build tree's for the
# build-tree package, the install tree's for the installed one. WHIRLBENCH_EXECUTABLE overrides.
set(WHIRLBENCH_PYTHON_EXECUTABLE_PATH "${CMAKE_BINARY_DIR}/bench/whirlbench")
configure_file(paths.py.in "${WHIRLBENCH_PYTHON_PACKAGE_DIR}/_paths.py" @ONLY)
# The interpreter's dist-packages relative to its prefix (Debian: lib/python3.X/dist-packages).
if(NOT DEFINED WHIRLBENCH_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" -c
            "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_path('data')))"
    OUTPUT_VARIABLE _whirlbench_pyrel OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0 OR _whirlbench_pyrel STREQUAL "")
    set(_whirlbench_pyrel "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
  endif()
  set(WHIRLBENCH_PYTHON_INSTALL_DIR "${_whirlbench_pyrel}" CACHE STRING
      "Where the whirlbench Python package is installed, relative to CMAKE_INSTALL_PREFIX")
endif()
file(RELATIVE_PATH WHIRLBENCH_PYTHON_EXECUTABLE_PATH
     "/prefix/${WHIRLBENCH_PYTHON_INSTALL_DIR}/whirlbench" "/prefix/${CMAKE_INSTALL_BINDIR}/whirlbench")
configure_file(paths.py.in "${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py" @ONLY)
install(TARGETS whirlbench_python LIBRARY DESTINATION "${WHIRLBENCH_PYTHON_INSTALL_DIR}/whirlbench")
install(FILES ${WHIRLBENCH_PYTHON_SOURCES} "${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py"
        DESTINATION "${WHIRLBENCH_PYTHON_INSTALL_DIR}/whirlbench")

# The pytest suite (and the examples, run by it), with the build-tree package on PYTHONPATH. It
# compares with the `whirlbench` executable's JSON, so it needs the bench.
if(WHIRLBENCH_BUILD_TESTS AND TARGET whirlbench)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest"
                  RESULT_VARIABLE _whirlbench_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_whirlbench_no_pytest)
    message(STATUS "whirlbench: pytest not found for ${Python3_EXECUTABLE}, Python tests off "
                   "(Debian: python3-pytest)")
  else()
    add_test(NAME python.pytest
             COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                     "${CMAKE_CURRENT_SOURCE_DIR}/tests"
             WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    set_tests_properties(python.pytest PROPERTIES
      LABELS python
      TIMEOUT 600
      ENVIRONMENT
        "PYTHONPATH=${CMAKE_BINARY_DIR}/python;WHIRLBENCH_EXECUTABLE=$<TARGET_FILE:whirlbench>;WHIRLBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  endif()
endif()
