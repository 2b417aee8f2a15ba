# Every tests/bench/test_*.cpp is one suite, labelled "bench". They may run the whirlbench
# executable (WHIRLBENCH_EXE) and find plugins in the build tree (WHIRLBENCH_PLUGIN_DIR).
if(NOT TARGET whirlbench)
  return()
endif()
# Time bound of each case (s): about 5 times the suite's slowest case, measured in Release with
# `ctest --preset release -j2` on a busy 2-core machine on 2026-12-18, and at least 10 s:
# report 39 s (the page rendered in Chromium), harness 18 s (shards merged into the full run),
# results 2 s, reference_cli 1.2 s, reference_common 0.3 s; figures 22 s at load average 5.8 and
# 105 s at 16 (one quick run of every experiment on four engines), onset_faceted 4.7 s at 5.8 and
# 20 s at 16, mujoco_shipped 1.7 s and 6.5 s.
set(bench_timeout_test_report 200)
set(bench_timeout_test_figures 300)
set(bench_timeout_test_onset_faceted 100)
set(bench_timeout_test_mujoco_shipped 40)
set(bench_timeout_test_harness 100)
# limits: the plan refused at its bounded planning memory takes 4.3 s on an idle machine.
set(bench_timeout_test_limits 40)
# merge_plan and exit_status: runs, shards and merges of quick reference runs, 4.8 s and 3.9 s on
# an idle machine when every worker still probed the nine plugins in child processes (workers now
# load only the plugins the run has probed); 40 s for a CI machine running two suites at once.
# worker_pool: shell workers, 2.6 s (a 2 s time limit waited out once); 40 s likewise.
set(bench_timeout_test_merge_plan 40)
set(bench_timeout_test_exit_status 40)
set(bench_timeout_test_worker_pool 40)
# readme_examples: three quick reference runs and about twenty commands, 6 s on an idle machine
# (the extended suite's plan alone 1.5 s).
set(bench_timeout_test_readme_examples 60)
# recipe: the docs table, now a section per plugin found (11 s for `recipe --table-for-docs` on
# the shared 2-core machine; DocsTableIsCurrent 34 s beside a parallel build), with room.
set(bench_timeout_test_recipe 120)
# engine_names: a quick reference run of three experiments (6 s on the shared 2-core machine)
# and two reports (gnuplot draws every figure), with room for a busy machine.
set(bench_timeout_test_engine_names 120)
file(GLOB bench_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
foreach(src ${bench_tests})
  get_filename_component(name ${src} NAME_WE)
  set(timeout 10)
  if(DEFINED bench_timeout_${name})
    set(timeout ${bench_timeout_${name}})
  endif()
  whirlbench_add_gtest(bench_${name} SOURCES ${src} LIBS whirlbench_cli LABELS bench
                       TIMEOUT ${timeout})
  target_compile_definitions(bench_${name} PRIVATE
    WHIRLBENCH_EXE="$<TARGET_FILE:whirlbench>"
    WHIRLBENCH_PLUGIN_DIR="${WHIRLBENCH_PLUGIN_BUILD_DIR}"
    WHIRLBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(bench_${name} whirlbench)
endforeach()
