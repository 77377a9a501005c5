# tools/python: the `smacfit` Python package, a pybind11 module (_smacfit) on the library code of
# the command line plus pure-Python modules. It is built into build/python (the top level adds
# this folder with that binary directory), which is importable (PYTHONPATH=build/python);
# `cmake --install` puts the package where Debian's python3 reads it for the prefix
# (install_package.cmake.in), or into SMACFIT_PYTHON_INSTALL_DIR when that is set.
#
# The interpreter is Debian's /usr/bin/python3 when there is one (python3-numpy and
# python3-distributed install there), whatever `python3` is first on the PATH; pass
# -DPython_EXECUTABLE=... for another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(SMACFIT_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/smacfit)
pybind11_add_module(smacfit_python MODULE NO_EXTRAS module.cpp)
set_target_properties(smacfit_python PROPERTIES
  OUTPUT_NAME _smacfit
  LIBRARY_OUTPUT_DIRECTORY ${SMACFIT_PYTHON_PACKAGE_DIR})
target_link_libraries(smacfit_python PRIVATE smacfit::cli smacfit_warnings)
target_include_directories(smacfit_python SYSTEM PRIVATE ${Python_INCLUDE_DIRS})

set(SMACFIT_PYTHON_SOURCES __init__.py errors.py dask.py)
foreach(source ${SMACFIT_PYTHON_SOURCES})
  configure_file(smacfit/${source} ${SMACFIT_PYTHON_PACKAGE_DIR}/${source} COPYONLY)
endforeach()

execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import sys; print(f'python{sys.version_info[0]}.{sys.version_info[1]}')"
  OUTPUT_VARIABLE SMACFIT_PYTHON_VERSION_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SMACFIT_PYTHON_INSTALL_DIR "" CACHE STRING
  "Where `cmake --install` puts the smacfit package, relative to the prefix; empty: \
lib/python3/dist-packages under /usr, lib/pythonX.Y/dist-packages under any other prefix")
# A build tree configured before the choice was made at install time has the old fixed default
# in its cache, which would put the .deb's package outside /usr/lib/python3/dist-packages.
if(SMACFIT_PYTHON_INSTALL_DIR STREQUAL "lib/${SMACFIT_PYTHON_VERSION_DIR}/dist-packages")
  set_property(CACHE SMACFIT_PYTHON_INSTALL_DIR PROPERTY VALUE "")
endif()
list(TRANSFORM SMACFIT_PYTHON_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/smacfit/
     OUTPUT_VARIABLE SMACFIT_PYTHON_SOURCE_PATHS)
list(TRANSFORM SMACFIT_PYTHON_SOURCE_PATHS PREPEND "\"")  # quoted in the script
list(TRANSFORM SMACFIT_PYTHON_SOURCE_PATHS APPEND "\"")
list(JOIN SMACFIT_PYTHON_SOURCE_PATHS " " SMACFIT_PYTHON_SOURCE_PATHS)
configure_file(install_package.cmake.in install_package.cmake.configured @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/install_package.cmake
     INPUT ${CMAKE_CURRENT_BINARY_DIR}/install_package.cmake.configured)
install(SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/install_package.cmake)
# The .deb's dependencies on the Python side (cmake/package.cmake): the module is built for this
# interpreter's version only.
set(SMACFIT_PYTHON_VERSION "${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}" PARENT_SCOPE)

if(SMACFIT_BUILD_TESTS)
  # python_test(<name> <script> [LABELS ...]): a test script run by the module's interpreter
  # against the build tree's package and program.
  function(python_test name script)
    cmake_parse_arguments(PARSE_ARGV 2 TEST "" "" "LABELS")
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/${script}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES
      ENVIRONMENT
        "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SMACFIT_BINARY=$<TARGET_FILE:smacfit>;SMACFIT_SOURCE_DIR=${PROJECT_SOURCE_DIR};SMACFIT_BUILD_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND};CPACK_COMMAND=${CMAKE_CPACK_COMMAND};PYTHONDONTWRITEBYTECODE=1"
      TIMEOUT 600)
    if(TEST_LABELS)
      set_tests_properties(python.${name} PROPERTIES LABELS "${TEST_LABELS}")
    endif()
  endfunction()
  python_test(bindings test_bindings.py LABELS python)
  python_test(round_trip test_round_trip.py LABELS python)
  python_test(dask test_dask.py LABELS python)
  python_test(interrupt test_interrupt.py LABELS python)
  python_test(install test_install.py LABELS python)
  python_test(unbuilt_package test_unbuilt_package.py LABELS python)
  python_test(deb test_deb.py LABELS python package)  # cpack and dpkg-shlibdeps: about 10 s
  # Both install the build tree (its install_manifest.txt): one at a time.
  set_tests_properties(python.install python.deb PROPERTIES RESOURCE_LOCK install_tree)
endif()
