# The MuJoCo plugin (whirlbench_engine_mujoco) and its benchmark. MuJoCo is optional: without it
# the plugin is switched off and the rest of the build goes on.
# The library and its header are looked up directly: Debian's mujocoConfig.cmake (2.2.2) lists an
# include directory of qhull that its packages do not install, and linking its imported target
# stops CMake's generate step.
find_path(WHIRLBENCH_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(WHIRLBENCH_MUJOCO_LIBRARY NAMES mujoco)
if(NOT WHIRLBENCH_MUJOCO_INCLUDE_DIR OR NOT WHIRLBENCH_MUJOCO_LIBRARY)
  message(STATUS "whirlbench: MuJoCo not found, mujoco plugin off")
  return()
endif()
file(STRINGS "${WHIRLBENCH_MUJOCO_INCLUDE_DIR}/mujoco/mujoco.h" WHIRLBENCH_MUJOCO_HEADER_LINE
     REGEX "#define mjVERSION_HEADER")
string(REGEX MATCH "[0-9]+" WHIRLBENCH_MUJOCO_HEADER_VERSION "${WHIRLBENCH_MUJOCO_HEADER_LINE}")
if(NOT WHIRLBENCH_MUJOCO_HEADER_VERSION OR WHIRLBENCH_MUJOCO_HEADER_VERSION LESS 220
   OR NOT WHIRLBENCH_MUJOCO_HEADER_VERSION LESS 230)
  # The adapter relies on 2.2's constraint internals (efc_aref, body_invweight0, the collision
  # table's signature): other versions need their own reading.
  message(STATUS "whirlbench: MuJoCo header version '${WHIRLBENCH_MUJOCO_HEADER_VERSION}' is not 2.2.x, mujoco plugin off")
  return()
endif()
message(STATUS "whirlbench: MuJoCo (header ${WHIRLBENCH_MUJOCO_HEADER_VERSION}) ${WHIRLBENCH_MUJOCO_LIBRARY}, mujoco plugin on")
add_library(whirlbench_mujoco_native INTERFACE)
target_include_directories(whirlbench_mujoco_native SYSTEM INTERFACE "${WHIRLBENCH_MUJOCO_INCLUDE_DIR}")
target_link_libraries(whirlbench_mujoco_native INTERFACE "${WHIRLBENCH_MUJOCO_LIBRARY}")

# The plugin installs a function of its own in MuJoCo's process-wide collision table (bore.hpp):
# NODELETE keeps it mapped after dlclose, as long as MuJoCo is.
whirlbench_add_engine(mujoco SOURCES engine_impl.cpp recipe.cpp bore.cpp
                      LIBS whirlbench_mujoco_native NODELETE)
