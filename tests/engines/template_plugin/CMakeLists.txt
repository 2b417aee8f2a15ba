# The template-folder test: engines/README.md's procedure followed step by step on a copy of the
# template engine folder (engines/reference), built as a plugin project outside the tree against
# the build tree's package (engines/CMakeLists.txt) and loaded through WHIRLBENCH_ENGINE_PATH
# (follow_procedure.cmake). check.cpp then asks the Registry for the copy: listed under its new
# name, no plugin shadowed, and one case run.
add_executable(engines_template_check check.cpp)
target_link_libraries(engines_template_check PRIVATE whirlbench::engines whirlbench::core)
whirlbench_set_warnings(engines_template_check)
add_dependencies(engines_template_check whirlbench_engine_plugins)

# 300 s: the whole test (the copy's configure, its build of three sources, the check) took 22 s to
# 46 s in Release on the busy 2-core machine (`ctest --preset release -R engines_template_plugin`,
# four runs, 2026-12-18), with room for a loaded machine.
math(EXPR template_timeout "300 * ${WHIRLBENCH_TEST_TIMEOUT_SCALE}")
add_test(NAME engines_template_plugin
         COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DPACKAGE_DIR=${WHIRLBENCH_PACKAGE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DCHECK=$<TARGET_FILE:engines_template_check>
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE} "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/follow_procedure.cmake")
set_tests_properties(engines_template_plugin PROPERTIES LABELS "engines;template"
                     TIMEOUT ${template_timeout})
