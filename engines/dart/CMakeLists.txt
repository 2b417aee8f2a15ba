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
whirlbench_add_engine(dart SOURCES engine_impl.cpp bore.cpp LIBS dart)
