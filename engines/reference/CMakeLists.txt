# The reference plugin (whirlbench_engine_reference): the core's exact event-driven integrator
# behind the Engine interface, so every experiment and test can run with no third-party engine.
# It needs nothing beyond whirlbench itself and is always built.
whirlbench_add_engine(reference SOURCES engine_impl.cpp recipe.cpp LIBS whirlbench_version_header)
