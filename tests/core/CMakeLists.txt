# Every tests/core/test_*.cpp is one suite, labelled "core" (the sanitizer preset runs these).
find_package(Boost 1.74 REQUIRED)  # Odeint for independent numerical checks
# Time bound of each case (s): about 5 times the suite's slowest case, measured in Release with
# `ctest --preset release -j2` on a busy 2-core machine on 2026-12-18, and at least 10 s. Slowest
# cases measured: free_flight 2.5 s (the 50-digit series), flight_law 1.2 s, every other core
# suite under 0.7 s (full_model_vs_closed_forms 0.17 s: with a wrong right-hand side its
# iterations can run on without end; the bound turns that into a failure).
set(core_timeout_test_free_flight 15)
file(GLOB core_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
# Every core suite, for a preset that builds only some targets (the fuzz preset builds these and
# the fuzz targets: one sanitizer build serves both in CI).
add_custom_target(whirlbench_core_tests)
foreach(src ${core_tests})
  get_filename_component(name ${src} NAME_WE)
  set(timeout 10)
  if(DEFINED core_timeout_${name})
    set(timeout ${core_timeout_${name}})
  endif()
  whirlbench_add_gtest(core_${name} SOURCES ${src} LIBS whirlbench::core Boost::headers LABELS core
                       TIMEOUT ${timeout})
  add_dependencies(whirlbench_core_tests core_${name})
endforeach()
