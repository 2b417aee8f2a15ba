# The engine-neutral layer: the interface library (no engine headers), the plugin loader, the
# observer and the shared scenarios; and whirlbench_add_engine_plugin(), which every engine folder
# uses to build its plugin module.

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

# A plugin exports exactly one symbol, the entry point: everything else (whirlbench, the engine's
# own static code, template instantiations) stays local, so two engines that export the same
# names (Bullet's float32 and float64 builds) can live in one process.
set(WHIRLBENCH_PLUGIN_VERSION_SCRIPT "${CMAKE_BINARY_DIR}/whirlbench_plugin.map")
file(WRITE "${WHIRLBENCH_PLUGIN_VERSION_SCRIPT}"
     "{\n  global: whirlbench_engine_plugin;\n  local: *;\n};\n")

# Every plugin target, so tests and the executable can depend on them.
add_custom_target(whirlbench_engine_plugins)

# whirlbench_add_engine_plugin(<name> SOURCES ... [LIBS ...] [OUTPUT_DIRECTORY dir] [NO_INSTALL])
# Builds the MODULE library whirlbench_engine_<name> with hidden visibility, linked statically with
# whirlbench::engines and whirlbench::core, into ${WHIRLBENCH_PLUGIN_BUILD_DIR} (or
# OUTPUT_DIRECTORY), installed into ${WHIRLBENCH_PLUGIN_INSTALL_DIR} unless NO_INSTALL.
function(whirlbench_add_engine_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBS" ${ARGN})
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
  target_compile_definitions(${target} PRIVATE WHIRLBENCH_PLUGIN_NAME="${name}")
  whirlbench_set_warnings(${target})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION "${WHIRLBENCH_PLUGIN_INSTALL_DIR}")
  endif()
  add_dependencies(whirlbench_engine_plugins ${target})
  set_property(GLOBAL APPEND PROPERTY WHIRLBENCH_ENGINE_PLUGIN_TARGETS ${target})
endfunction()

# whirlbench_add_recipe_test(<engine> SOURCES ... [LIBS ...])
# The engine's native recipe test (engines/<name>/recipe_test.cpp: a flat-wall scene of its own,
# the engine's recipe applied, measured with whirlbench/engines/recipe_check.hpp), built as the
# GoogleTest suite engines_test_recipe_<engine> (labels engines, recipe) when tests are on and
# GoogleTest is found. SOURCES: the test and the adapter sources it needs (native types stay in
# the engine's folder); LIBS: the engine's own libraries.
function(whirlbench_add_recipe_test engine)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT WHIRLBENCH_BUILD_TESTS)
    return()
  endif()
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    message(STATUS "whirlbench: GoogleTest not found, ${engine} recipe test off")
    return()
  endif()
  include(GoogleTest)
  enable_testing()
  # 60 s: the suite measured at about 1-3 s in Release on the busy 2-core machine, with room.
  whirlbench_add_gtest(engines_test_recipe_${engine} SOURCES ${ARG_SOURCES}
                       LIBS whirlbench::engines whirlbench::core ${ARG_LIBS}
                       LABELS "engines;recipe" TIMEOUT 60)
endfunction()
