# The reference plugin (whirlbench_engine_reference): the core's exact event-driven integrator
# behind the Engine interface, so every experiment and test can run with no third-party engine.
# It needs nothing beyond whirlbench itself and is always built.
whirlbench_add_engine_plugin(reference SOURCES plugin.cpp engine_impl.cpp recipe.cpp)
target_link_libraries(whirlbench_engine_reference PRIVATE whirlbench_version_header)
