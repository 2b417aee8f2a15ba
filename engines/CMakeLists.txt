# The engine-neutral interface library (no engine headers), the plugin loader and the observer.
# The plugins below are built when their engine is found; a missing engine switches its plugin off.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/interface.cmake")
  include(interface.cmake)
endif()

foreach(engine reference bullet ode mujoco dart simbody box2d siconos)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${engine}/CMakeLists.txt")
    if(engine STREQUAL "reference" OR WHIRLBENCH_BUILD_ENGINES)
      add_subdirectory(${engine})
    endif()
  endif()
endforeach()

# The build tree as a CMake package, for a plugin project outside the tree (engines/README.md,
# "Outside the tree"): find_package(whirlbench CONFIG REQUIRED) with
# -Dwhirlbench_DIR=<build>/whirlbench-package imports whirlbench::core, whirlbench::engines and the
# version header, and defines whirlbench_add_engine (interface.cmake).
set(WHIRLBENCH_PACKAGE_DIR "${CMAKE_BINARY_DIR}/whirlbench-package" CACHE INTERNAL
    "the build tree as a CMake package")
export(EXPORT whirlbenchTargets NAMESPACE whirlbench::
       FILE "${WHIRLBENCH_PACKAGE_DIR}/whirlbenchTargets.cmake")
export(TARGETS whirlbench_version_header FILE "${WHIRLBENCH_PACKAGE_DIR}/whirlbenchVersionHeader.cmake")
file(WRITE "${WHIRLBENCH_PACKAGE_DIR}/whirlbenchConfig.cmake" "\
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
find_dependency(Boost 1.74)
include(\"\${CMAKE_CURRENT_LIST_DIR}/whirlbenchTargets.cmake\")
include(\"\${CMAKE_CURRENT_LIST_DIR}/whirlbenchVersionHeader.cmake\")
include(\"${CMAKE_CURRENT_SOURCE_DIR}/interface.cmake\")
")
