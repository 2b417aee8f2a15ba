# Every tests/core/test_*.cpp is one suite, labelled "core" (the sanitizer preset runs these).
find_package(Boost 1.74 REQUIRED)  # Odeint for independent numerical checks
file(GLOB core_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
foreach(src ${core_tests})
  get_filename_component(name ${src} NAME_WE)
  whirlbench_add_gtest(core_${name} SOURCES ${src} LIBS whirlbench::core Boost::headers LABELS core)
endforeach()
