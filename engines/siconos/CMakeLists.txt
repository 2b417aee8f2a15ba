# The Siconos plugin (whirlbench_engine_siconos) and its benchmark. Siconos is optional: without
# its kernel and numerics libraries and headers the plugin is switched off and the rest of the
# build goes on. Debian 12's libsiconos-kernel-dev 4.4.0 installs a CMake config (calling itself
# 4.5.0) that fails unless the separate `siconos` script package is installed too, so the
# libraries are found directly and wrapped in one imported target here.
find_path(SICONOS_KERNEL_INCLUDE_DIR SiconosKernel.hpp PATH_SUFFIXES siconos/kernel)
find_path(SICONOS_NUMERICS_INCLUDE_DIR SiconosNumerics.h PATH_SUFFIXES siconos/numerics)
find_library(SICONOS_KERNEL_LIBRARY siconos_kernel)
find_library(SICONOS_NUMERICS_LIBRARY siconos_numerics)
find_package(Boost QUIET)
if(NOT (SICONOS_KERNEL_INCLUDE_DIR AND SICONOS_NUMERICS_INCLUDE_DIR AND SICONOS_KERNEL_LIBRARY
        AND SICONOS_NUMERICS_LIBRARY AND Boost_FOUND))
  message(STATUS "whirlbench: Siconos not found, siconos plugin off")
  return()
endif()
# The version the package's CMake config states (its folder name), for provenance.
file(GLOB _siconos_config_dirs LIST_DIRECTORIES true "/usr/lib/cmake/siconos-*")
set(SICONOS_VERSION "unknown")
if(_siconos_config_dirs)
  list(GET _siconos_config_dirs 0 _siconos_dir)
  string(REGEX REPLACE ".*siconos-" "" SICONOS_VERSION "${_siconos_dir}")
endif()
get_filename_component(_siconos_root_inc "${SICONOS_KERNEL_INCLUDE_DIR}/.." ABSOLUTE)
find_path(SICONOS_SUITESPARSE_INCLUDE_DIR cs.h PATH_SUFFIXES suitesparse)
add_library(whirlbench_siconos_native INTERFACE)
target_include_directories(whirlbench_siconos_native SYSTEM INTERFACE
  "${_siconos_root_inc}" "${SICONOS_KERNEL_INCLUDE_DIR}" "${SICONOS_NUMERICS_INCLUDE_DIR}"
  "${SICONOS_SUITESPARSE_INCLUDE_DIR}")
target_link_libraries(whirlbench_siconos_native INTERFACE
  ${SICONOS_KERNEL_LIBRARY} ${SICONOS_NUMERICS_LIBRARY} Boost::boost)
message(STATUS "whirlbench: Siconos (CMake config ${SICONOS_VERSION}), siconos plugin on")

# Siconos' headers include Boost uBLAS, whose storage (Boost 1.74, Debian 12) calls
# std::allocator::construct, removed in C++20: the files that include them are compiled as C++17
# (a source file's own -std flag comes after the target's, and the later one wins), as Siconos
# itself is (its targets require cxx_std_17).
set_source_files_properties(plugin.cpp engine_impl.cpp bore.cpp blas_threads.cpp benchmark.cpp
                            recipe_test.cpp test_siconos.cpp
                            PROPERTIES COMPILE_OPTIONS "-std=c++17")
whirlbench_add_engine(siconos SOURCES engine_impl.cpp bore.cpp blas_threads.cpp
                      LIBS whirlbench_siconos_native
                      DEFINITIONS WHIRLBENCH_SICONOS_VERSION="${SICONOS_VERSION}")
# The plugin's own tests (tests/engines/CMakeLists.txt builds them from these sources).
set(WHIRLBENCH_SICONOS_TEST_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/test_siconos.cpp"
    "${CMAKE_CURRENT_SOURCE_DIR}/engine_impl.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/bore.cpp"
    "${CMAKE_CURRENT_SOURCE_DIR}/blas_threads.cpp" CACHE INTERNAL "the Siconos plugin's test sources")
