# The engine-neutral layer's suites, labelled "engines": the plugin loader (with plugins built
# outside engines/), the contact mappings, the observer, and the cross-engine conformance suite,
# written once and instantiated per engine plugin found in the build tree's plugin folder.
if(NOT TARGET whirlbench::engines)
  return()
endif()

add_subdirectory(fake_plugin)
add_subdirectory(template_plugin)

# Time bounds of each case (s, whirlbench_add_gtest's TIMEOUT): about 5 times the suite's slowest
# case measured in Release with `ctest --preset release -j2` on a busy 2-core machine on
# 2026-12-18, at least 10 s: registry 5.5 s (PluginsExportOnlyTheEntryPoint runs nm), conformance
# 12 s (Bullet on the faceted bore), observer and contact mapping under 0.3 s.

# whirlbench_add_plugin_suite(<name> SOURCES ... [LABELS ...] [TIMEOUT s] [DEFINITIONS ...])
# A suite that loads the build tree's plugins: WHIRLBENCH_TEST_PLUGIN_DIR names their folder, and
# the suite is built after them.
function(whirlbench_add_plugin_suite name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LABELS;DEFINITIONS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 10)
  endif()
  whirlbench_add_gtest(${name} SOURCES ${ARG_SOURCES} LIBS whirlbench::engines
                       LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
  target_compile_definitions(${name} PRIVATE
    WHIRLBENCH_TEST_PLUGIN_DIR="${WHIRLBENCH_PLUGIN_BUILD_DIR}" ${ARG_DEFINITIONS})
  add_dependencies(${name} whirlbench_engine_plugins)
endfunction()

whirlbench_add_plugin_suite(engines_test_registry SOURCES test_registry.cpp LABELS engines
  TIMEOUT 30 DEFINITIONS WHIRLBENCH_FAKE_PLUGIN_DIR="${FAKE_PLUGIN_DIR}"
                         WHIRLBENCH_FAKE_BAD_PLUGIN_DIR="${FAKE_BAD_PLUGIN_DIR}")
add_dependencies(engines_test_registry whirlbench_fake_plugins)

whirlbench_add_gtest(engines_test_contact_mapping SOURCES test_contact_mapping.cpp
                     LIBS whirlbench::engines LABELS engines)
whirlbench_add_gtest(engines_test_observer SOURCES test_observer.cpp LIBS whirlbench::engines
                     LABELS engines)

# The conformance suite: one set of cases per engine plugin in the build tree's plugin folder,
# listed after the build (gtest_discover_tests). The plugin targets are compiled into the suite as
# a definition, so that adding or removing an engine rebuilds it and lists its cases anew.
get_property(plugin_targets GLOBAL PROPERTY WHIRLBENCH_ENGINE_PLUGIN_TARGETS)
list(JOIN plugin_targets "," plugin_targets)
whirlbench_add_plugin_suite(engines_test_conformance SOURCES test_conformance.cpp
  LABELS "engines;conformance" TIMEOUT 60
  DEFINITIONS WHIRLBENCH_TEST_PLUGIN_TARGETS="${plugin_targets}")

# Thread safety: per variant of every engine plugin whose EngineInfo says it is thread safe, the
# same case run in four threads at once equals the serial run bit for bit (0.4 s to 6 s per
# variant, measured in Release on a busy 2-core machine; the slowest Bullet's faceted bore).
whirlbench_add_plugin_suite(engines_test_thread_safety SOURCES test_thread_safety.cpp
  LABELS "engines;conformance" TIMEOUT 60)

# The observer's health checks against synthetic streams, and per engine plugin the default
# suite's evolution cases that a frame error once turned unhealthy.
# Its slowest case, Simbody's hard-impact exits, took 15.6 s of CPU (20 s wall at load 5): 90 s.
whirlbench_add_plugin_suite(engines_test_observer_health SOURCES test_observer_health.cpp
  LABELS "engines;conformance" TIMEOUT 90)

# The shared faceted-bore polygon, and per engine plugin that its faceted mesh is that polygon.
whirlbench_add_plugin_suite(engines_test_bore_polygon SOURCES test_bore_polygon.cpp
  LABELS engines)

# The rigid engines' conformance against the rigid closed forms (eq 7, eqs 8-10), per engine
# plugin variant whose capabilities say ContactLaw::rigid.
whirlbench_add_plugin_suite(engines_test_rigid_conformance SOURCES test_rigid_conformance.cpp
  LABELS "engines;conformance" TIMEOUT 60)

# The Siconos plugin's own tests (engines/siconos/test_siconos.cpp, with the plugin's sources:
# compiled as C++17 there, see engines/siconos/CMakeLists.txt): the rigid closed forms it is
# handed, determinism, refusals. Only when the plugin is built.
if(TARGET whirlbench_siconos_native)
  whirlbench_add_gtest(engines_test_siconos SOURCES ${WHIRLBENCH_SICONOS_TEST_SOURCES}
                       LIBS whirlbench::engines whirlbench::core whirlbench_siconos_native
                       LABELS "engines;siconos" TIMEOUT 60)
  set_source_files_properties(${WHIRLBENCH_SICONOS_TEST_SOURCES} TARGET_DIRECTORY
                              engines_test_siconos PROPERTIES COMPILE_OPTIONS "-std=c++17")
endif()
