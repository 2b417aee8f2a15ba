# Shared compile settings: warnings on, and clean (-Werror only in CI's presets).
function(whirlbench_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
endfunction()

# One helper for adding a GoogleTest suite (MuJoCo's mujoco_test, manif's manif_add_gtest).
# whirlbench_add_gtest(NAME SOURCES ... LIBS ... [LABELS ...])
function(whirlbench_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  whirlbench_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
