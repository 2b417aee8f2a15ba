# The Box2D plugin (whirlbench_engine_box2d) and its benchmark. Box2D is optional: without it the
# plugin is switched off and the rest of the build goes on.
find_package(box2d QUIET CONFIG)
if(NOT box2d_FOUND)
  message(STATUS "whirlbench: Box2D not found, box2d plugin off")
  return()
endif()
message(STATUS "whirlbench: Box2D ${box2d_VERSION} (float32), box2d plugin on")

whirlbench_add_engine_plugin(box2d
  SOURCES plugin.cpp engine_impl.cpp bore.cpp
  LIBS box2d::box2d)
target_compile_definitions(whirlbench_engine_box2d PRIVATE WHIRLBENCH_BOX2D_VERSION="${box2d_VERSION}")

# Steps per second through the Engine interface against a bare loop of the same Box2D calls.
if(WHIRLBENCH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(whirlbench_benchmark_box2d benchmark.cpp engine_impl.cpp bore.cpp)
    target_link_libraries(whirlbench_benchmark_box2d PRIVATE whirlbench::engines whirlbench::core
                                                             box2d::box2d benchmark::benchmark)
    target_compile_definitions(whirlbench_benchmark_box2d PRIVATE
                               WHIRLBENCH_BOX2D_VERSION="${box2d_VERSION}")
    whirlbench_set_warnings(whirlbench_benchmark_box2d)
  else()
    message(STATUS "whirlbench: Google Benchmark not found, Box2D benchmark off")
  endif()
endif()

# The native recipe test: Box2D's recipe applied in a flat-wall scene of its own.
whirlbench_add_recipe_test(box2d SOURCES recipe_test.cpp engine_impl.cpp bore.cpp
                           LIBS box2d::box2d)
if(TARGET engines_test_recipe_box2d)
  target_compile_definitions(engines_test_recipe_box2d PRIVATE
                             WHIRLBENCH_BOX2D_VERSION="${box2d_VERSION}")
endif()
