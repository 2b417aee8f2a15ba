# Every tests/bench/test_*.cpp is one suite, labelled "bench". They may run the whirlbench
# executable (WHIRLBENCH_EXE) and find plugins in the build tree (WHIRLBENCH_PLUGIN_DIR).
if(NOT TARGET whirlbench)
  return()
endif()
file(GLOB bench_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
foreach(src ${bench_tests})
  get_filename_component(name ${src} NAME_WE)
  whirlbench_add_gtest(bench_${name} SOURCES ${src} LIBS whirlbench_cli LABELS bench)
  target_compile_definitions(bench_${name} PRIVATE
    WHIRLBENCH_EXE="$<TARGET_FILE:whirlbench>"
    WHIRLBENCH_PLUGIN_DIR="${WHIRLBENCH_PLUGIN_BUILD_DIR}"
    WHIRLBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(bench_${name} whirlbench)
endforeach()
