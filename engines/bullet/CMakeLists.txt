# The Bullet plugins and their benchmark. Bullet is optional: without its double-precision build
# (bullet-float64.pc, which defines BT_USE_DOUBLE_PRECISION) the plugin is switched off and the
# rest of the build goes on. Its single-precision build (bullet.pc), where installed, gives a second
# plugin, bullet-float32, from the same sources: both export the same Bullet symbol names, which is
# why plugins are loaded RTLD_LOCAL with hidden visibility.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(WHIRLBENCH_BULLET64 QUIET IMPORTED_TARGET bullet-float64)
endif()
if(NOT WHIRLBENCH_BULLET64_FOUND)
  message(STATUS "whirlbench: Bullet (bullet-float64) not found, bullet plugin off")
  return()
endif()
if(NOT WHIRLBENCH_BULLET64_CFLAGS_OTHER MATCHES "BT_USE_DOUBLE_PRECISION")
  message(STATUS "whirlbench: bullet-float64.pc does not define BT_USE_DOUBLE_PRECISION, bullet plugin off")
  return()
endif()
message(STATUS "whirlbench: Bullet ${WHIRLBENCH_BULLET64_VERSION} (float64), bullet plugin on")

whirlbench_add_engine(bullet SOURCES engine_impl.cpp recipe.cpp bore.cpp
                      LIBS PkgConfig::WHIRLBENCH_BULLET64)

pkg_check_modules(WHIRLBENCH_BULLET32 QUIET IMPORTED_TARGET bullet)
if(WHIRLBENCH_BULLET32_FOUND AND NOT WHIRLBENCH_BULLET32_CFLAGS_OTHER MATCHES "BT_USE_DOUBLE_PRECISION")
  message(STATUS "whirlbench: Bullet ${WHIRLBENCH_BULLET32_VERSION} (float32), bullet-float32 plugin on")
  whirlbench_add_engine_plugin(bullet-float32
    SOURCES plugin.cpp engine_impl.cpp recipe.cpp bore.cpp
    LIBS PkgConfig::WHIRLBENCH_BULLET32)
else()
  message(STATUS "whirlbench: Bullet single precision (bullet.pc) not found, bullet-float32 plugin off")
endif()
