find_package(GTest REQUIRED)
include(GoogleTest)

# Each folder is one part's suites: core (the reference), engines (one suite instantiated per
# engine plugin found), bench (the command line, harness, results and report).
foreach(part core engines bench)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()
