find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

# Shared command-line pieces: scene files (TOML, SI), JSON output, error reporting.
file(GLOB WHIRLBENCH_COMMON_SOURCES CONFIGURE_DEPENDS common/*.cpp)
# `whirlbench reference ...`: the paper's maps and the exact integrator from the command line.
file(GLOB WHIRLBENCH_REFERENCE_SOURCES CONFIGURE_DEPENDS reference/*.cpp)
# `whirlbench run|list|report|merge|compare|engines`: experiments, runner, results, report.
file(GLOB WHIRLBENCH_HARNESS_SOURCES CONFIGURE_DEPENDS harness/*.cpp harness/experiments/*.cpp)
# `whirlbench recipe`: an engine's native contact parameters for a Kelvin-Voigt wall.
file(GLOB WHIRLBENCH_RECIPE_SOURCES CONFIGURE_DEPENDS recipe/*.cpp)

add_library(whirlbench_cli STATIC ${WHIRLBENCH_COMMON_SOURCES} ${WHIRLBENCH_REFERENCE_SOURCES}
                                  ${WHIRLBENCH_HARNESS_SOURCES} ${WHIRLBENCH_RECIPE_SOURCES})
target_include_directories(whirlbench_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# fmt is compiled into the few files that use it (their header-only forms), not
# loaded as shared libraries by every start of whirlbench, whatever the command: each shared
# library costs the dynamic loader a mapping, its relocations and symbol look-ups
# (bench/benchmarks/startup_benchmarks.cpp measures start-up). A new file using it joins its
# list here (without it, it fails to link).
target_link_libraries(whirlbench_cli PUBLIC whirlbench::core whirlbench_version_header CLI11::CLI11
                                            nlohmann_json::nlohmann_json)
target_include_directories(whirlbench_cli SYSTEM PRIVATE ${TOMLPP_INCLUDE_DIRS})
get_target_property(WHIRLBENCH_FMT_INCLUDE fmt::fmt-header-only INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(whirlbench_cli SYSTEM PRIVATE ${WHIRLBENCH_FMT_INCLUDE})
set_property(
  SOURCE common/table.cpp reference/precession_commands.cpp reference/runner.cpp
         reference/simulate_command.cpp
  APPEND PROPERTY COMPILE_DEFINITIONS FMT_HEADER_ONLY=1)
# toml++ stays the shared library: compiled into these files in its header-only form, its debug
# assertions (and, under NDEBUG, the assumptions they become) fail on malformed TOML such as
# "[.b.c]" (found by the fuzz targets); the ASCII check before parsing (scene_io.hpp) covers only
# the non-ASCII whitespace defect.
target_link_libraries(whirlbench_cli PUBLIC PkgConfig::TOMLPP)
if(TARGET whirlbench::engines)
  target_link_libraries(whirlbench_cli PUBLIC whirlbench::engines)
endif()
whirlbench_set_warnings(whirlbench_cli)
# libpng (optional): the report checks that every gnuplot image drew something, and the report
# test decodes the browser's screenshot.
# Linked statically where the static archives are installed (one shared library fewer to load
# at every start, as for fmt above).
find_package(PNG QUIET)
find_library(WHIRLBENCH_PNG_STATIC NAMES libpng16.a libpng.a)
find_library(WHIRLBENCH_ZLIB_STATIC NAMES libz.a)
if(PNG_FOUND AND WHIRLBENCH_PNG_STATIC AND WHIRLBENCH_ZLIB_STATIC)
  target_include_directories(whirlbench_cli SYSTEM PUBLIC ${PNG_INCLUDE_DIRS})
  target_link_libraries(whirlbench_cli PUBLIC ${WHIRLBENCH_PNG_STATIC} ${WHIRLBENCH_ZLIB_STATIC} m)
  target_compile_definitions(whirlbench_cli PUBLIC WHIRLBENCH_HAVE_PNG=1)
elseif(PNG_FOUND)
  target_link_libraries(whirlbench_cli PUBLIC PNG::PNG)
  target_compile_definitions(whirlbench_cli PUBLIC WHIRLBENCH_HAVE_PNG=1)
else()
  message(STATUS "whirlbench: libpng not found, plot images are embedded unchecked")
endif()

add_executable(whirlbench src/main.cpp)
target_link_libraries(whirlbench PRIVATE whirlbench_cli)
whirlbench_set_warnings(whirlbench)
# `whirlbench run` loads the plugins from the build tree: build them with the executable.
if(TARGET whirlbench_engine_plugins)
  add_dependencies(whirlbench whirlbench_engine_plugins)
endif()
install(TARGETS whirlbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Google Benchmark cases (speed is measured here, never in unit tests).
find_package(benchmark QUIET)
file(GLOB WHIRLBENCH_BENCHMARK_SOURCES CONFIGURE_DEPENDS benchmarks/*.cpp)
if(benchmark_FOUND AND WHIRLBENCH_BENCHMARK_SOURCES)
  add_executable(whirlbench_benchmarks ${WHIRLBENCH_BENCHMARK_SOURCES})
  target_link_libraries(whirlbench_benchmarks PRIVATE whirlbench_cli benchmark::benchmark
                                                      benchmark::benchmark_main)
  # The start-up benchmarks (startup_benchmarks.cpp) run whirlbench and the lightest C++ process
  # linked the same way, side by side.
  add_executable(whirlbench_startup_baseline benchmarks/baseline/main.cpp)
  whirlbench_set_warnings(whirlbench_startup_baseline)
  add_dependencies(whirlbench_benchmarks whirlbench whirlbench_startup_baseline)
  target_compile_definitions(
    whirlbench_benchmarks
    PRIVATE WHIRLBENCH_EXECUTABLE="$<TARGET_FILE:whirlbench>"
            WHIRLBENCH_STARTUP_BASELINE="$<TARGET_FILE:whirlbench_startup_baseline>")
elseif(NOT benchmark_FOUND)
  message(STATUS "whirlbench: Google Benchmark not found, benchmarks off")
endif()
