# The ODE plugin (whirlbench_engine_ode) and its benchmark. ODE is optional: without it, or with a
# single-precision build of it, the plugin is switched off and the rest of the build goes on.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ODE QUIET IMPORTED_TARGET ode)
endif()
if(NOT ODE_FOUND)
  message(STATUS "whirlbench: ODE not found, ode plugin off")
  return()
endif()

# The adapter needs ODE in double precision (dDOUBLE): the reference and the other engines are.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_INCLUDES ${ODE_INCLUDE_DIRS})
set(CMAKE_REQUIRED_DEFINITIONS ${ODE_CFLAGS_OTHER})
check_cxx_source_compiles([[
#include <ode/ode.h>
#ifndef dDOUBLE
#error ODE is not double precision
#endif
static_assert(sizeof(dReal) == sizeof(double), "dReal is not double");
int main() { return 0; }
]] WHIRLBENCH_ODE_IS_DOUBLE)
unset(CMAKE_REQUIRED_INCLUDES)
unset(CMAKE_REQUIRED_DEFINITIONS)
if(NOT WHIRLBENCH_ODE_IS_DOUBLE)
  message(STATUS "whirlbench: ODE ${ODE_VERSION} is not double precision, ode plugin off")
  return()
endif()
message(STATUS "whirlbench: ODE ${ODE_VERSION} (double precision), ode plugin on")

whirlbench_add_engine_plugin(ode
  SOURCES plugin.cpp engine_impl.cpp recipe.cpp bore.cpp
  LIBS PkgConfig::ODE)
target_compile_definitions(whirlbench_engine_ode PRIVATE WHIRLBENCH_ODE_VERSION="${ODE_VERSION}")
# The plugin hands ODE pointers into itself that outlive any one engine (the exact bore's geom
# class and collider, the message handler): keep it mapped after dlclose.
target_link_options(whirlbench_engine_ode PRIVATE "LINKER:-z,nodelete")

# Steps per second through the Engine interface against a bare loop of the same ODE calls.
if(WHIRLBENCH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(whirlbench_benchmark_ode benchmark.cpp engine_impl.cpp recipe.cpp bore.cpp)
    target_link_libraries(whirlbench_benchmark_ode PRIVATE whirlbench::engines whirlbench::core
                                                           PkgConfig::ODE benchmark::benchmark)
    target_compile_definitions(whirlbench_benchmark_ode PRIVATE
                               WHIRLBENCH_ODE_VERSION="${ODE_VERSION}")
    whirlbench_set_warnings(whirlbench_benchmark_ode)
  else()
    message(STATUS "whirlbench: Google Benchmark not found, ODE benchmark off")
  endif()
endif()

# The native recipe test: ODE's recipe applied in a flat-wall scene of its own.
whirlbench_add_recipe_test(ode SOURCES recipe_test.cpp engine_impl.cpp recipe.cpp bore.cpp
                           LIBS PkgConfig::ODE)
if(TARGET engines_test_recipe_ode)
  target_compile_definitions(engines_test_recipe_ode PRIVATE
                             WHIRLBENCH_ODE_VERSION="${ODE_VERSION}")
endif()
