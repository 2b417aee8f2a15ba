# A small engine plugin built outside engines/, the way a user adds an engine without rebuilding
# whirlbench: only the public headers and the exported libraries, loaded at run time through
# WHIRLBENCH_ENGINE_PATH. Three modules land in their own folder (not the build tree's plugin
# folder): a good one, one built for another plugin ABI version, and one without the entry point.
set(FAKE_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/plugins" PARENT_SCOPE)
set(fake_dir "${CMAKE_CURRENT_BINARY_DIR}/plugins")

function(add_fake_plugin name)
  cmake_parse_arguments(ARG "" "" "DEFINITIONS" ${ARGN})
  add_library(${name} MODULE fake_engine.cpp)
  target_link_libraries(${name} PRIVATE whirlbench::engines whirlbench::core)
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  set_target_properties(${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${fake_dir}")
  whirlbench_set_warnings(${name})
endfunction()

add_fake_plugin(whirlbench_engine_fake DEFINITIONS FAKE_ENGINE_NAME="fake")
# Claims the next ABI version: the loader must refuse it and say why.
add_fake_plugin(whirlbench_engine_fake_future_abi
  DEFINITIONS FAKE_ENGINE_NAME="fake_future_abi" FAKE_ABI_OFFSET=1)
# Exports no entry point at all.
add_fake_plugin(whirlbench_engine_fake_no_entry
  DEFINITIONS FAKE_ENGINE_NAME="fake_no_entry" FAKE_NO_ENTRY_POINT=1)

add_custom_target(whirlbench_fake_plugins DEPENDS
  whirlbench_engine_fake whirlbench_engine_fake_future_abi whirlbench_engine_fake_no_entry)
