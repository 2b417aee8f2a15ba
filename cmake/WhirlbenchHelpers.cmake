# Shared compile settings: warnings on, and clean (-Werror only in CI's presets).
function(whirlbench_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
endfunction()

# Time bounds of the test cases, so that a hang fails fast instead of stalling the run. Each
# GoogleTest case is one CTest test; its TIMEOUT is the suite's bound (seconds, sized from the
# suite's slowest case as measured in Release: see the suites' CMakeLists.txt) times this scale.
# Sanitizer builds run slower: under AddressSanitizer + UndefinedBehaviorSanitizer
# (`ctest --preset sanitize -j2`, 2026-12-18) the slowest core case took 5.1 s against 2.5 s in
# Release, the next 2.7 s against 1.2 s (about 2x); their bounds are scaled by 5.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(_whirlbench_default_timeout_scale 5)
else()
  set(_whirlbench_default_timeout_scale 1)
endif()
set(WHIRLBENCH_TEST_TIMEOUT_SCALE ${_whirlbench_default_timeout_scale} CACHE STRING
    "Factor on every test case's TIMEOUT (5 under sanitizers, else 1)")

# One helper for adding a GoogleTest suite (MuJoCo's mujoco_test, manif's manif_add_gtest).
# whirlbench_add_gtest(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT seconds])
# TIMEOUT (default 10 s) bounds each of the suite's cases, times WHIRLBENCH_TEST_TIMEOUT_SCALE.
function(whirlbench_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 10)
  endif()
  math(EXPR timeout "${ARG_TIMEOUT} * ${WHIRLBENCH_TEST_TIMEOUT_SCALE}")
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  # tests/support/: the set-up the suites share.
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  whirlbench_set_warnings(${name})
  # gtest_discover_tests flattens PROPERTIES into one list, so a test with two labels
  # ("engines;conformance") would get the first as its label and the second as a property name.
  # The labels are set instead by a script CTest includes after the discovered tests: it applies
  # them to the list of test names discovery defines (<name>_TESTS).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
  if(ARG_LABELS)
    set(script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(CONFIGURE OUTPUT "${script}" @ONLY
         CONTENT "if(DEFINED @name@_TESTS)\n  set_tests_properties(\${@name@_TESTS} PROPERTIES LABELS \"@ARG_LABELS@\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
  endif()
endfunction()
