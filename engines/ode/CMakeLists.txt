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

# The plugin hands ODE pointers into itself that outlive any one engine (the exact bore's geom
# class and collider, the message handler): NODELETE keeps it mapped after dlclose.
whirlbench_add_engine(ode SOURCES engine_impl.cpp recipe.cpp bore.cpp LIBS PkgConfig::ODE
                      DEFINITIONS WHIRLBENCH_ODE_VERSION="${ODE_VERSION}" NODELETE)
