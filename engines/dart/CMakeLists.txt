# The DART plugin (whirlbench_engine_dart) and its benchmark. DART is optional: without it the
# plugin is switched off and the rest of the build goes on.
find_package(DART 6.12 CONFIG QUIET)
if(NOT DART_FOUND OR NOT TARGET dart)
  message(STATUS "whirlbench: DART 6.12 not found, dart plugin off")
  return()
endif()
message(STATUS "whirlbench: DART ${DART_VERSION} (float64), dart plugin on")

# The target carries DART's include folder and its libraries (FCL, assimp, Eigen) and asks for
# C++17 at least, which the project's C++20 meets (pkg-config's -std=c++11 is not used).
whirlbench_add_engine_plugin(dart
  SOURCES plugin.cpp engine_impl.cpp bore.cpp
  LIBS dart)

# Steps per second through the Engine interface against a bare loop of the same DART calls.
if(WHIRLBENCH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(whirlbench_benchmark_dart benchmark.cpp engine_impl.cpp bore.cpp)
    target_link_libraries(whirlbench_benchmark_dart PRIVATE whirlbench::engines whirlbench::core
                                                            dart benchmark::benchmark)
    whirlbench_set_warnings(whirlbench_benchmark_dart)
  else()
    message(STATUS "whirlbench: Google Benchmark not found, DART benchmark off")
  endif()
endif()

# The native recipe test: DART's recipe applied in a flat-wall scene of its own.
whirlbench_add_recipe_test(dart SOURCES recipe_test.cpp engine_impl.cpp bore.cpp LIBS dart)
