# The fuzz targets: each is one LLVMFuzzerTestOneInput in one file. With BLOCKRUN_FUZZ (clang;
# see README.md here) each links libFuzzer's main; the libraries are then built with
# -fsanitize=fuzzer-no-link,address,undefined by the top-level CMakeLists. In every build with
# tests, each also links replay_main.cpp, and ctest replays the seeds and the kept crashes
# (fuzz/regressions/<target>/) through it: a crash once found stays fixed, also under gcc.
set(BLOCKRUN_FUZZ_TARGETS diagram robot csv)
set(fuzz_diagram_LINK blockrun_blocks)
set(fuzz_robot_LINK blockrun_robot)
set(fuzz_csv_LINK blockrun_blocks blockrun_testing)
# The replays count as one of the test programs BLOCKRUN_TEST_PROGRAMS picks (tests/CMakeLists.txt),
# named fuzz_replay: built with "all" or when the list names it. CI's ThreadSanitizer build lists
# analysis_tests and cli_tests: the replays run on one thread, and the plain build runs them.
set(BLOCKRUN_FUZZ_REPLAY OFF)
if(NOT BLOCKRUN_FUZZ AND BLOCKRUN_TESTS)
  if(BLOCKRUN_TEST_PROGRAMS STREQUAL "all" OR "fuzz_replay" IN_LIST BLOCKRUN_TEST_PROGRAMS)
    set(BLOCKRUN_FUZZ_REPLAY ON)
  endif()
endif()

foreach(name IN LISTS BLOCKRUN_FUZZ_TARGETS)
  set(target fuzz_${name})
  if(BLOCKRUN_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  elseif(BLOCKRUN_FUZZ_REPLAY)
    set(target fuzz_${name}_replay)
    add_executable(${target} fuzz_${name}.cpp replay_main.cpp)
  else()
    continue()
  endif()
  target_link_libraries(${target} PRIVATE ${fuzz_${name}_LINK})
  target_compile_definitions(${target} PRIVATE BLOCKRUN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endforeach()

if(BLOCKRUN_FUZZ)
  add_custom_target(fuzzers DEPENDS fuzz_diagram fuzz_robot fuzz_csv)
elseif(BLOCKRUN_FUZZ_REPLAY)
  # The seeds (fuzz/seeds.sh lists them, for fuzz/run.sh too) and every kept crash, once each:
  # seeds.sh runs the replay with its target's seed files after the arguments given here.
  set(src ${PROJECT_SOURCE_DIR})
  add_test(NAME fuzz_replay_diagram
    COMMAND sh ${src}/fuzz/seeds.sh diagram $<TARGET_FILE:fuzz_diagram_replay> ${src}/fuzz/regressions/diagram)
  add_test(NAME fuzz_replay_robot
    COMMAND sh ${src}/fuzz/seeds.sh robot $<TARGET_FILE:fuzz_robot_replay> ${src}/fuzz/regressions/robot)
  add_test(NAME fuzz_replay_csv
    COMMAND sh ${src}/fuzz/seeds.sh csv $<TARGET_FILE:fuzz_csv_replay> --prefix-csv ${src}/fuzz/regressions/csv)
endif()
