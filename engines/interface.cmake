# The engine-neutral layer: the interface library (no engine headers), the plugin loader, the
# observer and the shared scenarios; and the functions every engine folder calls
# (whirlbench_add_engine and the three it is made of). A plugin project outside the tree includes
# this file after importing whirlbench::engines and whirlbench::core: then only the functions are
# defined.

if(NOT TARGET whirlbench::engines)
  add_library(whirlbench_engines STATIC
    ${CMAKE_CURRENT_LIST_DIR}/src/engine.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/adapter_support.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/contact_mapping.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/registry.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/observer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/scaling.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/run.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/scenarios.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/bore_polygon.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/recipe.cpp
  )
  add_library(whirlbench::engines ALIAS whirlbench_engines)
  target_include_directories(whirlbench_engines PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(whirlbench_engines PUBLIC whirlbench::core PRIVATE ${CMAKE_DL_LIBS})
  target_compile_features(whirlbench_engines PUBLIC cxx_std_20)
  set_target_properties(whirlbench_engines PROPERTIES
    EXPORT_NAME engines OUTPUT_NAME whirlbench_engines POSITION_INDEPENDENT_CODE ON)
  whirlbench_set_warnings(whirlbench_engines)

  # Where the loader looks (engines/src/registry.cpp): the build tree's plugin folder, and the
  # install tree's, both relative to the executable (<exe>/../<libdir>/whirlbench/plugins) and
  # under the configured install prefix.
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/src/registry.cpp PROPERTIES
    COMPILE_DEFINITIONS
    "WHIRLBENCH_PLUGIN_BUILD_DIR=\"${WHIRLBENCH_PLUGIN_BUILD_DIR}\";WHIRLBENCH_PLUGIN_INSTALL_RELDIR=\"${WHIRLBENCH_PLUGIN_INSTALL_DIR}\";WHIRLBENCH_INSTALL_PREFIX=\"${CMAKE_INSTALL_PREFIX}\"")

  install(TARGETS whirlbench_engines EXPORT whirlbenchTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_LIST_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
if(NOT COMMAND whirlbench_set_warnings)
  include("${CMAKE_CURRENT_LIST_DIR}/../cmake/WhirlbenchHelpers.cmake")
endif()
include(GNUInstallDirs)
if(NOT DEFINED WHIRLBENCH_PLUGIN_BUILD_DIR)
  set(WHIRLBENCH_PLUGIN_BUILD_DIR "${CMAKE_BINARY_DIR}/plugins")
endif()
if(NOT DEFINED WHIRLBENCH_PLUGIN_INSTALL_DIR)
  set(WHIRLBENCH_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/whirlbench/plugins")
endif()

# A plugin exports exactly one symbol, the entry point: everything else (whirlbench, the engine's
# own static code, template instantiations) stays local, so two engines that export the same
# names (Bullet's float32 and float64 builds) can live in one process.
set(WHIRLBENCH_PLUGIN_VERSION_SCRIPT "${CMAKE_BINARY_DIR}/whirlbench_plugin.map")
file(WRITE "${WHIRLBENCH_PLUGIN_VERSION_SCRIPT}"
     "{\n  global: whirlbench_engine_plugin;\n  local: *;\n};\n")

# Every plugin target, so tests and the executable can depend on them.
add_custom_target(whirlbench_engine_plugins)

# whirlbench_add_engine_plugin(<name> SOURCES ... [LIBS ...] [DEFINITIONS ...] [NODELETE]
#                              [OUTPUT_DIRECTORY dir] [NO_INSTALL])
# Builds the MODULE library whirlbench_engine_<name> with hidden visibility, linked statically with
# whirlbench::engines and whirlbench::core, into ${WHIRLBENCH_PLUGIN_BUILD_DIR} (or
# OUTPUT_DIRECTORY), installed into ${WHIRLBENCH_PLUGIN_INSTALL_DIR} unless NO_INSTALL. NODELETE
# keeps the module mapped after dlclose (for an engine that keeps pointers into it).
function(whirlbench_add_engine_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL;NODELETE" "OUTPUT_DIRECTORY" "SOURCES;LIBS;DEFINITIONS"
                        ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "whirlbench_add_engine_plugin(${name}): SOURCES is required")
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    set(ARG_OUTPUT_DIRECTORY "${WHIRLBENCH_PLUGIN_BUILD_DIR}")
  endif()
  set(target whirlbench_engine_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE whirlbench::engines whirlbench::core ${ARG_LIBS})
  set_target_properties(${target} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${ARG_OUTPUT_DIRECTORY}"
    LINK_DEPENDS "${WHIRLBENCH_PLUGIN_VERSION_SCRIPT}")
  target_link_options(${target} PRIVATE
    "LINKER:--version-script=${WHIRLBENCH_PLUGIN_VERSION_SCRIPT}" "LINKER:--no-undefined")
  target_compile_definitions(${target} PRIVATE WHIRLBENCH_PLUGIN_NAME="${name}" ${ARG_DEFINITIONS})
  if(ARG_NODELETE)
    target_link_options(${target} PRIVATE "LINKER:-z,nodelete")
  endif()
  whirlbench_set_warnings(${target})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION "${WHIRLBENCH_PLUGIN_INSTALL_DIR}")
  endif()
  add_dependencies(whirlbench_engine_plugins ${target})
  set_property(GLOBAL APPEND PROPERTY WHIRLBENCH_ENGINE_PLUGIN_TARGETS ${target})
endfunction()

# _whirlbench_engine_target(<option> <package> <package's name> <what> <arguments>...)
# The start of an engine's optional target (a macro, so that its return() leaves the calling
# function): reads SOURCES, LIBS and DEFINITIONS into ARG_*, then returns unless <option> is on
# and find_package(<package>) finds it (its imported targets then exist in the calling folder),
# with a STATUS line when only the package is missing.
macro(_whirlbench_engine_target option package package_name what)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFINITIONS" ${ARGN})
  if(NOT ${option})
    return()
  endif()
  find_package(${package} QUIET)
  if(NOT ${package}_FOUND)
    message(STATUS "whirlbench: ${package_name} not found, ${what} off")
    return()
  endif()
endmacro()

# whirlbench_add_recipe_test(<engine> SOURCES ... [LIBS ...] [DEFINITIONS ...])
# The engine's native recipe test (engines/<name>/recipe_test.cpp: a flat-wall scene of its own,
# the engine's recipe applied, measured with whirlbench/engines/recipe_check.hpp), built as the
# GoogleTest suite engines_test_recipe_<engine> (labels engines, recipe) when tests are on and
# GoogleTest is found. SOURCES: the test and the adapter sources it needs (native types stay in
# the engine's folder); LIBS: the engine's own libraries; DEFINITIONS: its compile definitions.
function(whirlbench_add_recipe_test engine)
  _whirlbench_engine_target(WHIRLBENCH_BUILD_TESTS GTest "GoogleTest" "${engine} recipe test"
                             ${ARGN})
  include(GoogleTest)
  enable_testing()
  # 60 s: the suite measured at about 1-3 s in Release on the busy 2-core machine, with room.
  whirlbench_add_gtest(engines_test_recipe_${engine} SOURCES ${ARG_SOURCES}
                       LIBS whirlbench::engines whirlbench::core ${ARG_LIBS}
                       LABELS "engines;recipe" TIMEOUT 60)
  target_compile_definitions(engines_test_recipe_${engine} PRIVATE ${ARG_DEFINITIONS})
endfunction()

# whirlbench_add_engine_benchmark(<engine> SOURCES ... [LIBS ...] [DEFINITIONS ...])
# The engine's micro-benchmark (engines/<name>/benchmark.cpp, on
# whirlbench/engines/benchmark_support.hpp), built as whirlbench_benchmark_<engine> when the bench
# is on and Google Benchmark is found (else switched off with a STATUS message). SOURCES: the
# benchmark and the adapter sources it needs; LIBS, DEFINITIONS: the engine's own.
function(whirlbench_add_engine_benchmark engine)
  _whirlbench_engine_target(WHIRLBENCH_BUILD_BENCH benchmark "Google Benchmark"
                             "${engine} benchmark" ${ARGN})
  set(target whirlbench_benchmark_${engine})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE whirlbench::engines whirlbench::core ${ARG_LIBS}
                                          benchmark::benchmark)
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS})
  whirlbench_set_warnings(${target})
endfunction()

# whirlbench_add_engine(<name> [SOURCES ...] [LIBS ...] [DEFINITIONS ...] [NODELETE])
# An engine folder's three targets from one list of adapter sources (SOURCES, without plugin.cpp,
# benchmark.cpp and recipe_test.cpp), its libraries and compile definitions: the plugin
# (plugin.cpp + SOURCES, whirlbench_add_engine_plugin; NODELETE as there), the micro-benchmark
# where the folder has benchmark.cpp (whirlbench_add_engine_benchmark) and the native recipe test
# where it has recipe_test.cpp (whirlbench_add_recipe_test).
function(whirlbench_add_engine name)
  cmake_parse_arguments(ARG "NODELETE" "" "SOURCES;LIBS;DEFINITIONS" ${ARGN})
  set(nodelete "")
  if(ARG_NODELETE)
    set(nodelete NODELETE)
  endif()
  whirlbench_add_engine_plugin(${name} SOURCES plugin.cpp ${ARG_SOURCES} LIBS ${ARG_LIBS}
                               DEFINITIONS ${ARG_DEFINITIONS} ${nodelete})
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/benchmark.cpp")
    whirlbench_add_engine_benchmark(${name} SOURCES benchmark.cpp ${ARG_SOURCES}
                                    LIBS ${ARG_LIBS} DEFINITIONS ${ARG_DEFINITIONS})
  endif()
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/recipe_test.cpp")
    whirlbench_add_recipe_test(${name} SOURCES recipe_test.cpp ${ARG_SOURCES}
                               LIBS ${ARG_LIBS} DEFINITIONS ${ARG_DEFINITIONS})
  endif()
endfunction()
