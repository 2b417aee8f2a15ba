# The engine-neutral layer's suites, labelled "engines": the plugin loader (with plugins built
# outside engines/), the contact mappings, the observer, and the cross-engine conformance suite,
# written once and instantiated per engine plugin found in the build tree's plugin folder.
if(NOT TARGET whirlbench::engines)
  return()
endif()

add_subdirectory(fake_plugin)

whirlbench_add_gtest(engines_test_registry SOURCES test_registry.cpp LIBS whirlbench::engines
                     LABELS engines)
target_compile_definitions(engines_test_registry PRIVATE
  WHIRLBENCH_FAKE_PLUGIN_DIR="${FAKE_PLUGIN_DIR}"
  WHIRLBENCH_TEST_PLUGIN_DIR="${WHIRLBENCH_PLUGIN_BUILD_DIR}")
add_dependencies(engines_test_registry whirlbench_fake_plugins whirlbench_engine_plugins)

whirlbench_add_gtest(engines_test_contact_mapping SOURCES test_contact_mapping.cpp
                     LIBS whirlbench::engines LABELS engines)
whirlbench_add_gtest(engines_test_observer SOURCES test_observer.cpp LIBS whirlbench::engines
                     LABELS engines)

# The conformance suite lists its cases from the plugins present when ctest runs (PRE_TEST), so
# an engine whose plugin appears or disappears gets or loses its own CTest entries.
add_executable(engines_test_conformance test_conformance.cpp)
target_link_libraries(engines_test_conformance PRIVATE whirlbench::engines GTest::gtest
                                                       GTest::gtest_main)
target_compile_definitions(engines_test_conformance PRIVATE
  WHIRLBENCH_TEST_PLUGIN_DIR="${WHIRLBENCH_PLUGIN_BUILD_DIR}")
whirlbench_set_warnings(engines_test_conformance)
add_dependencies(engines_test_conformance whirlbench_engine_plugins)
gtest_discover_tests(engines_test_conformance DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "engines;conformance")
