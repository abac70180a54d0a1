find_package(GTest REQUIRED)
include(GoogleTest)

# For the test code that must step aside under the sanitizers (the malloc counter, ulimit -v),
# ASan's build and TSan's alike: clang has neither __SANITIZE_ADDRESS__ nor __SANITIZE_THREAD__.
if(BLOCKRUN_SANITIZED)
  add_compile_definitions(BLOCKRUN_SANITIZE=1)
endif()

# tests/ mirrors the sources: tests/engine/load/ tests engine/load/, tests/blocks/math/ blocks/math/;
# tests/diagrams/ (the shipped diagrams' claims) and tests/cli/ (the real program) are system tests.
# One test program per area, made of its folders' own .cpp files (DIRS, not their subfolders), so
# areas build (and fail) apart. BLOCKRUN_TEST_PROGRAMS picks some of them (CI's sanitizer builds:
# engine_tests;blocks_tests;cli_tests with ASan, analysis_tests;cli_tests with TSan); fuzz_replay
# names the fuzz targets' replays (fuzz/CMakeLists.txt).
set(BLOCKRUN_TEST_PROGRAMS "all" CACHE STRING "The test programs to build: all, or a list such as engine_tests;cli_tests")
# The test programs' own code is compiled with less optimization than the libraries it tests:
# the libraries keep the build's flags (-O3 in Release, what users run), while the tests' own
# code (gtest's macros, Eigen expressions written out for expected values) took two thirds of a
# build from scratch and needs no speed. -O1 in an unsanitized build keeps GCC's folding of
# constant expressions as in the libraries; -O0 under the sanitizers keeps every check and
# compiles 2.5 times faster than their -O1 (benchmarks/README.md, "The build's own time").
# Set it empty to build the tests with the build's own flags.
if(BLOCKRUN_SANITIZED)
  set(default_test_flags -O0)
elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo|MinSizeRel)$")
  set(default_test_flags -O1)
else()
  set(default_test_flags "")
endif()
set(BLOCKRUN_TEST_CXX_FLAGS "${default_test_flags}" CACHE STRING
  "Compiler flags for the test programs' own code, after the build's (default: -O1, -O0 under sanitizers)")
function(blockrun_test_program target)
  cmake_parse_arguments(ARG "" "" "DIRS;LINK" ${ARGN})
  if(NOT BLOCKRUN_TEST_PROGRAMS STREQUAL "all" AND NOT target IN_LIST BLOCKRUN_TEST_PROGRAMS)
    return()
  endif()
  set(sources)
  foreach(dir IN LISTS ARG_DIRS)
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  if(NOT sources)
    return()
  endif()
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARG_LINK} GTest::gtest_main GTest::gmock)
  # One precompiled header for every test program, as for the libraries.
  get_property(pch_owner GLOBAL PROPERTY BLOCKRUN_TEST_PCH)
  if(pch_owner)
    target_precompile_headers(${target} REUSE_FROM ${pch_owner})
  else()
    target_precompile_headers(${target} PRIVATE ${BLOCKRUN_PCH} <gtest/gtest.h>)
    set_property(GLOBAL PROPERTY BLOCKRUN_TEST_PCH ${target})
  endif()
  target_compile_options(${target} PRIVATE ${BLOCKRUN_TEST_CXX_FLAGS})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # In a unity batch a fixture in a file's anonymous namespace is "used by" the batch file.
    target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
    # GCC 12 reports a false overflow in std::string's operator+ where it inlines it (its bugs
    # 105329 and 105651), which -O1 does in the tests' path building (a literal + a string).
    if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(${target} PRIVATE -Wno-stringop-overflow -Wno-stringop-overread)
    endif()
  endif()
  target_compile_definitions(${target} PRIVATE
    BLOCKRUN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BLOCKRUN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# The engine: its core, loading, compiling, running and the solvers; files (io) and sweeps
# (analysis) are programs of their own.
blockrun_test_program(engine_tests DIRS engine engine/load engine/compile engine/run engine/solvers
  LINK blockrun_blocks blockrun_testing)
# MAT-files and CSV: the test writes its own MAT-files with matio directly (levels 5 and 7.3),
# and SciPy (Debian's python3-scipy) writes levels 5 and 7 and reads blockrun's MAT logs back.
blockrun_test_program(io_tests DIRS engine/io LINK blockrun_blocks blockrun_testing PkgConfig::MATIO)
# (This script runs blockrun one diagram at a time, on one thread: the ASan build runs it under
# its sanitizers, the TSan build, with nothing to watch there, leaves it out; under TSan it was
# the slowest test.)
if(NOT BLOCKRUN_SANITIZE_THREAD)
  add_test(NAME matfile_scipy
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/engine/io/matfile_test.py $<TARGET_FILE:blockrun> ${PROJECT_SOURCE_DIR})
  set_tests_properties(matfile_scipy PROPERTIES TIMEOUT 300)
endif()
# Sweeps: the library's cases, reductions, results and refusals. CI also runs these under
# ThreadSanitizer.
blockrun_test_program(analysis_tests DIRS engine/analysis LINK blockrun_blocks blockrun_analysis)
# mpirun -np 3 on this machine against one process, always under a timeout.
if(TARGET blockrun_mpi AND MPIEXEC_EXECUTABLE)
  add_test(NAME sweep_mpirun
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/engine/analysis/mpi/mpi_test.sh $<TARGET_FILE:blockrun> ${MPIEXEC_EXECUTABLE}
            ${CMAKE_CURRENT_SOURCE_DIR}/engine/analysis/data/scara_K.json ${CMAKE_CURRENT_BINARY_DIR}/sweep_mpirun)
  set_tests_properties(sweep_mpirun PROPERTIES TIMEOUT 300)
  # One of the 3 processes killed mid-way: first another one, then process 0.
  foreach(victim 1 0)
    add_test(NAME sweep_mpirun_process_${victim}_killed
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/engine/analysis/mpi/mpi_kill_test.sh $<TARGET_FILE:blockrun> ${MPIEXEC_EXECUTABLE}
              ${CMAKE_CURRENT_SOURCE_DIR}/engine/analysis/data/scara_K_many.json ${CMAKE_CURRENT_BINARY_DIR}/sweep_mpirun_killed_${victim} ${victim})
    set_tests_properties(sweep_mpirun_process_${victim}_killed PROPERTIES TIMEOUT 120)
  endforeach()
endif()

# Every block's equations against hand-worked values, family by family.
blockrun_test_program(blocks_tests
  DIRS blocks blocks/sources blocks/math blocks/discrete blocks/continuous blocks/logic blocks/lookup blocks/robotics
  LINK blockrun_blocks blockrun_testing)
# The robot library, against hand-worked values, closed forms and Orocos KDL, the independent
# reference for kinematics and dynamics (a test-only dependency).
find_package(orocos_kdl QUIET)
set(KDL_LINK)
if(orocos_kdl_FOUND)
  set(KDL_LINK ${orocos_kdl_LIBRARIES})
  include_directories(${orocos_kdl_INCLUDE_DIRS})
endif()
blockrun_test_program(robot_tests DIRS blocks/robotics/robot LINK blockrun_robot ${KDL_LINK})
# The pictures: plots, the GIF encoder, the report page's content, sweep plots.
blockrun_test_program(pictures_tests DIRS blocks/pictures LINK blockrun_blocks)

# The layers: every library's includes name only libraries it links (tools/check_layers.py), so
# the engine knows no block and no library reaches up.
add_test(NAME layers_check COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})

# The seeds' claims measured on the shipped diagrams.
blockrun_test_program(diagram_tests DIRS diagrams LINK blockrun_blocks blockrun_testing blockrun_analysis)

# The real blockrun program: a catalogue of bad inputs (tests/cli/bad), `blockrun sweep` and
# `merge`, a schema check of the shipped diagrams, and examples/embed built with find_package
# against the installed package and against the build tree, and run (its add_subdirectory way
# builds blockrun again: checked by hand, docs/embedding.md).
blockrun_test_program(cli_tests DIRS cli LINK blockrun_blocks blockrun_analysis)
if(TARGET cli_tests)
  add_dependencies(cli_tests blockrun)
  # Each file is a catalogue with its own Case and Outcome: compiled one by one.
  set_target_properties(cli_tests PROPERTIES UNITY_BUILD OFF)
endif()
if(NOT BLOCKRUN_SANITIZE_THREAD)
  add_test(NAME schema_check
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_schema.py $<TARGET_FILE:blockrun> ${PROJECT_SOURCE_DIR})
endif()
# (Not in the sanitizer build: its installed libraries need the sanitizer runtime, which a plain
# find_package consumer does not link; the normal build runs it.)
if(NOT BLOCKRUN_SANITIZED)
  add_test(NAME embed_install
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/examples/embed_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(embed_install PROPERTIES TIMEOUT 900)
endif()

# The report page (blockrun --report) in a real browser, Debian's chromium headless: the SCARA
# Part 1 page measured (canvases drawn, a block's panel, the slider moving the arm and the plots'
# cursor, two screenshots), and every shipped diagram's page free of console errors. The C++ side
# runs under the sanitizers in pictures_tests (report_test.cpp), so the sanitizer builds skip these.
# The second opens every shipped diagram's page (four minutes): a slow check, registered only with
# -DBLOCKRUN_SLOW_TESTS=ON (README, "Slow checks").
option(BLOCKRUN_SLOW_TESTS "Also register the slow checks (every shipped diagram's report page in the browser)" OFF)
set(report_modes scara)
if(BLOCKRUN_SLOW_TESTS)
  list(APPEND report_modes all)
endif()
if(NOT BLOCKRUN_SANITIZED)
  foreach(mode IN LISTS report_modes)
    add_test(NAME report_browser_${mode}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/blocks/pictures/report/browser_test.py $<TARGET_FILE:blockrun>
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_${mode} ${mode})
    set_tests_properties(report_browser_${mode} PROPERTIES TIMEOUT 900)
  endforeach()
endif()

# The Python module (tools/python/, docs/python.md) with pytest (Debian's python3-pytest), against
# build/blockrun's CSV logs and messages; built and run only where the module is (not in the
# sanitizer builds).
if(TARGET blockrun_python)
  add_test(NAME python_tests
    COMMAND ${BLOCKRUN_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_tests PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${BLOCKRUN_PYTHON_DIR};BLOCKRUN_PROGRAM=$<TARGET_FILE:blockrun>;MPLBACKEND=Agg")
endif()
