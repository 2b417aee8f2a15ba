# The Simbody plugin (whirlbench_engine_simbody) and its benchmark. Simbody is optional: without it
# the plugin is switched off and the rest of the build goes on.
# Simbody's CMake package is used rather than pkg-config, whose flags carry -std=c++11.
find_package(Simbody 3.7 QUIET CONFIG)
if(NOT Simbody_FOUND)
  message(STATUS "whirlbench: Simbody (3.7 or later) not found, simbody plugin off")
  return()
endif()
message(STATUS "whirlbench: Simbody ${Simbody_VERSION}, simbody plugin on")
add_library(whirlbench_simbody_native INTERFACE)
target_include_directories(whirlbench_simbody_native SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_link_libraries(whirlbench_simbody_native INTERFACE ${Simbody_LIBRARIES})

# Simbody 3.7's headers do not compile as C++20 (their index types' operator==(int) makes the
# comparisons of two indices ambiguous with C++20's reversed candidates): the files that include
# them are compiled as C++17 (the last -std wins).
set_source_files_properties(plugin.cpp engine_impl.cpp bore.cpp benchmark.cpp
                            PROPERTIES COMPILE_OPTIONS "-std=c++17")

whirlbench_add_engine_plugin(simbody
  SOURCES plugin.cpp engine_impl.cpp bore.cpp
  LIBS whirlbench_simbody_native)
# Simbody keeps pointers into the plugin (the tracker's and generator's virtual tables) only for
# the life of a system, but its static type registries outlive it: keep the plugin mapped.
target_link_options(whirlbench_engine_simbody PRIVATE "LINKER:-z,nodelete")

# Steps per second through the Engine interface against a bare loop of the same Simbody calls.
if(WHIRLBENCH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(whirlbench_benchmark_simbody benchmark.cpp engine_impl.cpp bore.cpp)
    target_link_libraries(whirlbench_benchmark_simbody PRIVATE whirlbench::engines whirlbench::core
                                                               whirlbench_simbody_native
                                                               benchmark::benchmark)
    whirlbench_set_warnings(whirlbench_benchmark_simbody)
  else()
    message(STATUS "whirlbench: Google Benchmark not found, Simbody benchmark off")
  endif()
endif()

# The native recipe test: Simbody's recipe applied in a flat-wall scene of its own.
set_source_files_properties(recipe_test.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
whirlbench_add_recipe_test(simbody SOURCES recipe_test.cpp engine_impl.cpp bore.cpp
                           LIBS whirlbench_simbody_native)
if(TARGET engines_test_recipe_simbody)
  target_link_options(engines_test_recipe_simbody PRIVATE "LINKER:-z,nodelete")
endif()
