# The engine-neutral interface library (no engine headers), the plugin loader and the observer.
# The plugins below are built when their engine is found; a missing engine switches its plugin off.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/interface.cmake")
  include(interface.cmake)
endif()

foreach(engine reference bullet ode mujoco dart simbody box2d siconos)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${engine}/CMakeLists.txt")
    if(engine STREQUAL "reference" OR WHIRLBENCH_BUILD_ENGINES)
      add_subdirectory(${engine})
    endif()
  endif()
endforeach()
