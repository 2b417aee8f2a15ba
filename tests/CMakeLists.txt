find_package(GTest REQUIRED)
include(GoogleTest)

# Each folder is one part's suites: core (the reference), engines (one suite instantiated per
# engine plugin found), bench (the command line, harness, results and report).
set(WHIRLBENCH_TEST_PARTS "core;engines;bench" CACHE STRING "Which test folders to build")
foreach(part ${WHIRLBENCH_TEST_PARTS})
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()

# The fuzz targets' corpus replays (tests/fuzz) run with the bench part; the fuzz preset
# (WHIRLBENCH_FUZZ) builds only them.
option(WHIRLBENCH_FUZZ "Build the libFuzzer targets of tests/fuzz (clang, the fuzz preset)" OFF)
if("bench" IN_LIST WHIRLBENCH_TEST_PARTS OR WHIRLBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()
