cmake_minimum_required(VERSION 3.20)
project(smacfit VERSION 0.1.0 LANGUAGES CXX)

# smacfit: SMAC-style collision reconstruction. Folders depend one way only:
#   core (physics, no I/O) <- fit (residuals, optimisers) <- tools: case <- report <- cli

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SMACFIT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(SMACFIT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SMACFIT_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(SMACFIT_BUILD_FUZZERS "Build the libFuzzer targets (clang; tools/scripts/sanitize.sh)" OFF)
option(SMACFIT_BUILD_PYTHON "Build the Python module (pybind11; tools/python/)" ON)

# Warnings for our own targets only (not for third-party headers).
add_library(smacfit_warnings INTERFACE)
target_compile_options(smacfit_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                  -Wconversion -Wno-sign-conversion)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O2 (GCC bug
# 105329); they are not in our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(smacfit_warnings INTERFACE -Wno-restrict)
endif()
if(SMACFIT_WARNINGS_AS_ERRORS)
  target_compile_options(smacfit_warnings INTERFACE -Werror)
endif()
# Bit-for-bit reproducibility: forbid fused multiply-add contraction, whose use
# depends on the compiler's whim and would change results between builds.
add_compile_options(-ffp-contract=off)
# The libraries also go into the Python module (tools/python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# `cmake --install`: bin/smacfit, the Python package, the documents in share/doc/smacfit and
# the bundled cases in share/smacfit/cases (nothing else: the libraries are static and private).
include(GNUInstallDirs)
# Installing (and cpack, which installs first) builds nothing: `install` would otherwise depend
# on `all`, every test and benchmark (minutes here). Build smacfit and smacfit_python first
# (tools/scripts/package.sh does).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# libyaml: the case reader builds its document from the parser's events (tools/case/case_document.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(core)
add_subdirectory(fit)
add_subdirectory(tools)

if(SMACFIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SMACFIT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench bench)  # binaries in build/bench/
endif()
if(SMACFIT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz fuzz)  # binaries in build-asan/fuzz/
endif()
# After the tests: the module's tests are registered with them.
if(SMACFIT_BUILD_PYTHON)
  add_subdirectory(tools/python python)  # the package in build/python/
endif()

# What a user reads, in the repository's layout (so that the README's links work where it is
# installed); the licence also as `copyright`, where Debian looks for it. And the bundled cases.
file(GLOB SMACFIT_MODEL_DOCS RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/core/*.md ${PROJECT_SOURCE_DIR}/fit/*.md
     ${PROJECT_SOURCE_DIR}/tools/*.md ${PROJECT_SOURCE_DIR}/tools/*/*.md)
foreach(doc README.md LICENSE cases/case-format.md ${SMACFIT_MODEL_DOCS}
            tests/validation.md tests/robustness.md)
  get_filename_component(doc_dir ${doc} DIRECTORY)
  install(FILES ${doc} DESTINATION ${CMAKE_INSTALL_DOCDIR}/${doc_dir})
endforeach()
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright)
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/smacfit/cases
        FILES_MATCHING PATTERN "*.yaml")

include(cmake/package.cmake)
