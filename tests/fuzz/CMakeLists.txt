# Fuzz targets of the input readers (README "Testing", tests/fuzz/README.md). Each fuzz_<name>.cpp
# defines LLVMFuzzerTestOneInput around one reader; every build replays its seed corpus
# (corpus/<name>/) through replay_main.cpp as an ordinary test (label "fuzz"), and the fuzz preset
# (clang, WHIRLBENCH_FUZZ=ON) links the same sources with libFuzzer for scripts/fuzz.sh.
if(NOT TARGET whirlbench_cli)
  return()
endif()
set(fuzz_targets scene_toml config_toml batch_lines case_record)
add_custom_target(whirlbench_fuzz_targets)
foreach(name ${fuzz_targets})
  set(src "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp")
  add_executable(fuzz_replay_${name} ${src} replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} PRIVATE whirlbench_cli)
  whirlbench_set_warnings(fuzz_replay_${name})
  # A corpus input takes milliseconds; the largest corpus (about 40 files) well under 10 s.
  add_test(NAME fuzz_corpus_${name}
           COMMAND fuzz_replay_${name} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  math(EXPR timeout "20 * ${WHIRLBENCH_TEST_TIMEOUT_SCALE}")
  set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS "fuzz;bench" TIMEOUT ${timeout})
  add_dependencies(whirlbench_fuzz_targets fuzz_replay_${name})
  if(WHIRLBENCH_FUZZ)
    add_executable(fuzz_${name} ${src})
    target_link_libraries(fuzz_${name} PRIVATE whirlbench_cli)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    whirlbench_set_warnings(fuzz_${name})
    add_dependencies(whirlbench_fuzz_targets fuzz_${name})
  endif()
endforeach()
