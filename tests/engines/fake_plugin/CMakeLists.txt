# A small engine plugin built outside engines/, the way a user adds an engine without rebuilding
# whirlbench: only the public headers and the exported libraries, loaded at run time through
# WHIRLBENCH_ENGINE_PATH. Three modules land in their own folder (not the build tree's plugin
# folder): a good one, one built for another plugin ABI version, and one without the entry point.
set(FAKE_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/plugins" PARENT_SCOPE)
set(fake_dir "${CMAKE_CURRENT_BINARY_DIR}/plugins")
# Plugins that crash or hang while probed, in a folder of their own (the loader must name each
# and load the good ones beside them).
set(FAKE_BAD_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/bad_plugins" PARENT_SCOPE)

function(add_fake_plugin name)
  cmake_parse_arguments(ARG "" "DIR" "DEFINITIONS" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR "${fake_dir}")
  endif()
  add_library(${name} MODULE fake_engine.cpp)
  target_link_libraries(${name} PRIVATE whirlbench::engines whirlbench::core)
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  set_target_properties(${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${ARG_DIR}")
  whirlbench_set_warnings(${name})
endfunction()

add_fake_plugin(whirlbench_engine_fake DEFINITIONS FAKE_ENGINE_NAME="fake")
# Claims the next ABI version: the loader must refuse it and say why.
add_fake_plugin(whirlbench_engine_fake_future_abi
  DEFINITIONS FAKE_ENGINE_NAME="fake_future_abi" FAKE_ABI_OFFSET=1)
# Exports no entry point at all.
add_fake_plugin(whirlbench_engine_fake_no_entry
  DEFINITIONS FAKE_ENGINE_NAME="fake_no_entry" FAKE_NO_ENTRY_POINT=1)

set(bad_dir "${CMAKE_CURRENT_BINARY_DIR}/bad_plugins")
add_fake_plugin(whirlbench_engine_fake_crash_entry DIR "${bad_dir}"
  DEFINITIONS FAKE_ENGINE_NAME="fake_crash_entry" FAKE_CRASH_IN_ENTRY=1)
add_fake_plugin(whirlbench_engine_fake_crash_load DIR "${bad_dir}"
  DEFINITIONS FAKE_ENGINE_NAME="fake_crash_load" FAKE_CRASH_IN_CONSTRUCTOR=1)
add_fake_plugin(whirlbench_engine_fake_hang DIR "${bad_dir}"
  DEFINITIONS FAKE_ENGINE_NAME="fake_hang" FAKE_HANG_IN_ENTRY=1)
add_fake_plugin(whirlbench_engine_fake_malformed DIR "${bad_dir}"
  DEFINITIONS FAKE_ENGINE_NAME="fake_malformed" FAKE_MALFORMED_DESCRIPTOR=1)
# And a good one beside them.
add_fake_plugin(whirlbench_engine_fake_good DIR "${bad_dir}" DEFINITIONS FAKE_ENGINE_NAME="fake_good")

add_custom_target(whirlbench_fake_plugins DEPENDS
  whirlbench_engine_fake whirlbench_engine_fake_future_abi whirlbench_engine_fake_no_entry
  whirlbench_engine_fake_crash_entry whirlbench_engine_fake_crash_load whirlbench_engine_fake_hang
  whirlbench_engine_fake_malformed whirlbench_engine_fake_good)
