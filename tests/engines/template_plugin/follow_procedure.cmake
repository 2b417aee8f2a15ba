# engines/README.md's procedure, step by step, on a copy of the template folder (engines/reference):
#   cmake -DSOURCE_DIR=<source> -DPACKAGE_DIR=<build>/whirlbench-package -DWORK_DIR=<scratch>
#         -DCHECK=<engines_template_check> [-DCXX_COMPILER=...] [-DCXX_FLAGS=...] [-DBUILD_TYPE=...]
#         -P follow_procedure.cmake
# Fails (FATAL_ERROR) at the first step that does not go through.
cmake_minimum_required(VERSION 3.25)
foreach(var SOURCE_DIR PACKAGE_DIR WORK_DIR CHECK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "follow_procedure.cmake: -D${var}=... is required")
  endif()
endforeach()

# The new engine: its name (namespace and plugin name) and its class.
set(name template_copy)
set(class TemplateCopyEngine)
set(template "${SOURCE_DIR}/engines/reference")
set(project_dir "${WORK_DIR}/project")
set(folder "${project_dir}/${name}")
set(build_dir "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")

# 1. Copy the template folder (outside the tree: no entry in engines/CMakeLists.txt).
file(COPY "${template}/" DESTINATION "${folder}")

# 2. Rename, in every file of the copy: the namespace whirlbench::engines::reference, the class
#    ReferenceEngine, the engine name "reference" (plugin.cpp's descriptor and info().name, which
#    must agree) and the first argument of whirlbench_add_engine in CMakeLists.txt.
file(GLOB files "${folder}/*")
foreach(f IN LISTS files)
  file(READ "${f}" text)
  string(REPLACE "whirlbench::engines::reference" "whirlbench::engines::${name}" text "${text}")
  string(REPLACE "ReferenceEngine" "${class}" text "${text}")
  string(REPLACE "\"reference\"" "\"${name}\"" text "${text}")
  string(REPLACE "whirlbench_add_engine(reference " "whirlbench_add_engine(${name} " text "${text}")
  file(WRITE "${f}" "${text}")
endforeach()

# 3. (Replacing the native calls is the new engine's own work: the copy keeps the template's.)

# The plugin project outside the tree, as engines/README.md writes it.
file(WRITE "${project_dir}/CMakeLists.txt" "\
cmake_minimum_required(VERSION 3.25)
project(${name}_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(whirlbench CONFIG REQUIRED)
add_subdirectory(${name})
")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

set(configure_args -S "${project_dir}" -B "${build_dir}" "-Dwhirlbench_DIR=${PACKAGE_DIR}")
if(CXX_COMPILER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(CXX_FLAGS)
  list(APPEND configure_args "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
endif()
if(BUILD_TYPE)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
run("${CMAKE_COMMAND}" ${configure_args})
run("${CMAKE_COMMAND}" --build "${build_dir}")

# Load it through WHIRLBENCH_ENGINE_PATH and run one case.
set(ENV{WHIRLBENCH_ENGINE_PATH} "${build_dir}/plugins")
run("${CHECK}" "${name}" "${build_dir}/plugins")
