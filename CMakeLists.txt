cmake_minimum_required(VERSION 3.25)
project(whirlbench VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Exact reference and physics-engine validation bench for drillstring whirl")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(WhirlbenchHelpers)

option(WHIRLBENCH_BUILD_ENGINES "Build the physics-engine plugins that are found" ON)
option(WHIRLBENCH_BUILD_BENCH "Build the whirlbench executable and benchmarks" ON)
option(WHIRLBENCH_BUILD_TESTS "Build the test suites" ${PROJECT_IS_TOP_LEVEL})

# The commit is recorded in every result (provenance) and in --version: the header that carries
# it is written at every build (cmake/WriteVersion.cmake), so it never goes stale; a tarball build
# says "unknown".
find_package(Git QUIET)
set(WHIRLBENCH_VERSION_HEADER "${CMAKE_BINARY_DIR}/generated/whirlbench/version.hpp")
set(WHIRLBENCH_VERSION_ARGS -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
    -DOUTPUT=${WHIRLBENCH_VERSION_HEADER} -DPROJECT_VERSION=${PROJECT_VERSION}
    -DGIT_EXECUTABLE=${GIT_EXECUTABLE})
execute_process(COMMAND "${CMAKE_COMMAND}" ${WHIRLBENCH_VERSION_ARGS}
                -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/WriteVersion.cmake")
add_custom_target(whirlbench_version
  COMMAND "${CMAKE_COMMAND}" ${WHIRLBENCH_VERSION_ARGS}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/WriteVersion.cmake"
  BYPRODUCTS "${WHIRLBENCH_VERSION_HEADER}"
  COMMENT "whirlbench: version header from git describe")
add_library(whirlbench_version_header INTERFACE)
target_include_directories(whirlbench_version_header INTERFACE "${CMAKE_BINARY_DIR}/generated")
add_dependencies(whirlbench_version_header whirlbench_version)

# Plugins land in one folder of the build tree so the executable finds them without installing.
set(WHIRLBENCH_PLUGIN_BUILD_DIR "${CMAKE_BINARY_DIR}/plugins")
set(WHIRLBENCH_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/whirlbench/plugins")

# Testing on before the engines: their folders register the native recipe tests
# (whirlbench_add_recipe_test), which ctest finds only in directories added after enable_testing.
if(WHIRLBENCH_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(core)
add_subdirectory(engines)
if(WHIRLBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(WHIRLBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The Python package (pybind11): on where pybind11 and Debian's Python are found.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt")
  add_subdirectory(python)
endif()
