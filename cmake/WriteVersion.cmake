# Writes the version header (cmake/version.hpp.in) at build time, so that the commit stamped into
# `whirlbench --version`, every result's provenance and the reference engine's version is the one
# built, not the one configured. configure_file rewrites the header only when its text changes, so
# an unchanged commit recompiles nothing.
# Run with: cmake -DSOURCE_DIR=... -DOUTPUT=... -DPROJECT_VERSION=... -DGIT_EXECUTABLE=... -P
set(WHIRLBENCH_GIT_COMMIT "unknown")  # a tarball build, or no git
if(GIT_EXECUTABLE AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE status ERROR_QUIET)
  if(status EQUAL 0 AND commit)
    set(WHIRLBENCH_GIT_COMMIT "${commit}")
  endif()
endif()
configure_file("${SOURCE_DIR}/cmake/version.hpp.in" "${OUTPUT}" @ONLY)
