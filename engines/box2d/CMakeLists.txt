# The Box2D plugin (whirlbench_engine_box2d) and its benchmark. Box2D is optional: without it the
# plugin is switched off and the rest of the build goes on.
find_package(box2d QUIET CONFIG)
if(NOT box2d_FOUND)
  message(STATUS "whirlbench: Box2D not found, box2d plugin off")
  return()
endif()
message(STATUS "whirlbench: Box2D ${box2d_VERSION} (float32), box2d plugin on")

whirlbench_add_engine(box2d SOURCES engine_impl.cpp bore.cpp LIBS box2d::box2d
                      DEFINITIONS WHIRLBENCH_BOX2D_VERSION="${box2d_VERSION}")
