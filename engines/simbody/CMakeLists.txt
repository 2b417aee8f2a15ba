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
set_source_files_properties(plugin.cpp engine_impl.cpp bore.cpp benchmark.cpp recipe_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-std=c++17")

# Simbody keeps pointers into the plugin (the tracker's and generator's virtual tables) only for
# the life of a system, but its static type registries outlive it: NODELETE keeps the plugin
# mapped.
whirlbench_add_engine(simbody SOURCES engine_impl.cpp bore.cpp LIBS whirlbench_simbody_native
                      NODELETE)
