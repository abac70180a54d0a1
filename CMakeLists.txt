cmake_minimum_required(VERSION 3.22)
project(blockrun VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Built by another project's add_subdirectory (docs/embedding.md), blockrun leaves the build type
# and the install rules to that project, builds no tests, and builds its program only if asked
# (--target blockrun): the libraries are what that project links.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BLOCKRUN_TESTS "Build the tests (default: ON unless blockrun is another project's subdirectory)" ${PROJECT_IS_TOP_LEVEL})
option(BLOCKRUN_INSTALL "Add the install rules and the package in the build tree (default: ON unless blockrun is another project's subdirectory)" ${PROJECT_IS_TOP_LEVEL})
option(BLOCKRUN_BENCHMARKS "Build the benchmarks (benchmarks/README.md)" OFF)
option(BLOCKRUN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(BLOCKRUN_FUZZ "Also build the libFuzzer targets of fuzz/ (clang only; implies BLOCKRUN_SANITIZE; fuzz/README.md)" OFF)
option(BLOCKRUN_MPI "Build blockrun sweep with MPI (mpirun -np P blockrun sweep ...)" ON)
option(BLOCKRUN_SANITIZE_THREAD "Build with -fsanitize=thread (clang or gcc; not with BLOCKRUN_SANITIZE or BLOCKRUN_FUZZ)" OFF)
option(BLOCKRUN_PYTHON "Build the Python module (import blockrun, docs/python.md) when pybind11 and Python's headers are found (not in sanitizer builds)" ON)

# ThreadSanitizer and AddressSanitizer cannot share a program (each owns malloc and the address
# space), and libFuzzer's hooks come with ASan here: a TSan build is a build directory of its own.
if(BLOCKRUN_SANITIZE_THREAD AND (BLOCKRUN_SANITIZE OR BLOCKRUN_FUZZ))
  message(FATAL_ERROR "BLOCKRUN_SANITIZE_THREAD cannot be combined with BLOCKRUN_SANITIZE or BLOCKRUN_FUZZ "
    "(ThreadSanitizer and AddressSanitizer cannot share a program): configure a build directory of its own, "
    "CXX=clang++ cmake -S . -B build-tsan -DBLOCKRUN_SANITIZE_THREAD=ON, with BLOCKRUN_SANITIZE and BLOCKRUN_FUZZ OFF")
endif()
if(BLOCKRUN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BLOCKRUN_FUZZ needs clang: CXX=clang++ cmake -S . -B build-asan -DBLOCKRUN_FUZZ=ON")
  endif()
  set(BLOCKRUN_SANITIZE ON)
  # libFuzzer's coverage instrumentation in every library; fuzz/ links libFuzzer's main. The test
  # programs link the same libraries: the sanitizer runtime answers the coverage hooks there.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(BLOCKRUN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BLOCKRUN_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# Any sanitizer: what tests/ and fuzz/ step aside for (the malloc counter, ulimit -v, installing).
if(BLOCKRUN_SANITIZE OR BLOCKRUN_SANITIZE_THREAD)
  set(BLOCKRUN_SANITIZED ON)
else()
  set(BLOCKRUN_SANITIZED OFF)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(muparser REQUIRED)
# The variable-step solvers (ode45: ARKODE's Dormand-Prince; cvode: CVODE's BDF), Debian's libsundials-dev.
find_package(SUNDIALS 6 REQUIRED CONFIG)
set(BLOCKRUN_SUNDIALS SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
    SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
# MAT-files (FromWorkspace reads them, ToWorkspace writes them): Debian's libmatio-dev, levels 5,
# 7 and 7.3 (through HDF5); it ships a pkg-config file, no CMake package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# URDF robots (docs/diagram-format.md#51-urdf-robots): urdfdom, the parser ROS uses, and tinyxml2 for the lines of the file.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)

include(GNUInstallDirs)

# Unity builds: Eigen and nlohmann-json instantiate the same templates in every file that uses
# them, and that instantiation, not parsing (the precompiled headers below take care of that), is
# most of a file's compile time. Compiling a library's or a test program's sources in batches
# instantiates them once per batch: it halves a build from scratch on 2 cores (what CI and a new
# user do). -DBLOCKRUN_UNITY_BUILD=OFF compiles file by file (quicker after a one-file edit).
option(BLOCKRUN_UNITY_BUILD "Compile sources in batches (faster builds from scratch)" ON)
if(BLOCKRUN_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 10)
endif()

# Precompiled headers: Eigen and nlohmann-json dominate compile times on a 2-core machine.
set(BLOCKRUN_PCH <Eigen/Core> <Eigen/Dense> <nlohmann/json.hpp> <string> <vector> <map> <memory> <functional>)

# One folder, one library: a folder's CMakeLists.txt calls blockrun_library(NAME LINK ...) for
# the .cpp files in that folder (not its subfolders, which are libraries of their own), and links
# only libraries below it (docs/architecture.md draws the graph). The include root is the
# repository root ("engine/block.hpp", "blocks/math/gain.hpp"), and the same layout is installed
# under include/blockrun/.
set(BLOCKRUN_LIBRARIES "" CACHE INTERNAL "every library blockrun_library made, for install()")
function(blockrun_library target)
  cmake_parse_arguments(ARG "" "" "LINK;SOURCES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(${target} STATIC ${sources} ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/blockrun>)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  target_link_libraries(${target} PUBLIC ${ARG_LINK})
  # One precompiled header for every library (they share their flags): compiling Eigen and
  # nlohmann-json's headers once, not once per library.
  if(target STREQUAL "blockrun_engine")
    target_precompile_headers(${target} PRIVATE ${BLOCKRUN_PCH})
  else()
    target_precompile_headers(${target} REUSE_FROM blockrun_engine)
  endif()
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${target})
  # The installed package's name for it, here too: one CMakeLists links blockrun::blockrun_blocks
  # whether blockrun is found installed, in a build tree or built as a subdirectory.
  add_library(blockrun::${target} ALIAS ${target})
  set(BLOCKRUN_LIBRARIES ${BLOCKRUN_LIBRARIES} ${target} CACHE INTERNAL "")
endfunction()

# A library one source opens itself the first time it is needed (engine/io/shared_library.hpp)
# instead of linking it, so that the runs that never need it do not load it and all it brings:
# `source` of `target` gets its headers (INCLUDES) and, as the macro `macro`, the real path of the
# library `name` found (HINTS: pkg-config's folders).
function(blockrun_open_on_first_use target source macro name)
  cmake_parse_arguments(ARG "" "" "INCLUDES;HINTS" ${ARGN})
  find_library(${macro} NAMES ${name} HINTS ${ARG_HINTS} REQUIRED)
  get_filename_component(real "${${macro}}" REALPATH)
  target_include_directories(${target} PRIVATE ${ARG_INCLUDES})
  set_property(SOURCE ${source} APPEND PROPERTY COMPILE_DEFINITIONS ${macro}="${real}")
  target_link_libraries(${target} PRIVATE ${CMAKE_DL_LIBS})
endfunction()

find_package(Threads REQUIRED)
# The arm's animation, which blockrun draws itself: cairo (Debian's libcairo2-dev) draws its
# frames, their text through FreeType (libfreetype-dev), and giflib (libgif-dev) encodes the GIF,
# instead of a hand-written rasteriser and LZW coder: the same pictures, drawn faster, encoded as
# fast, the whole SCARA Part 1 run within a few percent. cairo ships a pkg-config file, no CMake
# package.
find_package(Freetype REQUIRED)
pkg_check_modules(CAIRO REQUIRED cairo-ft)
find_package(GIF REQUIRED)
# Sweeps across machines (`mpirun -np P blockrun sweep`): Debian's Open MPI (libopenmpi-dev,
# openmpi-bin), because it is what clusters run. -DBLOCKRUN_MPI=OFF builds without.
if(BLOCKRUN_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # MPI's C API from C++, without the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(WARNING "MPI not found: blockrun sweep runs on one machine only (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
endif()
# The libraries, lowest first: the engine (which knows no block and no robot), the block library
# with the robot library and the pictures, then the program.
add_subdirectory(engine)
add_subdirectory(blocks)
if(PROJECT_IS_TOP_LEVEL)
  add_subdirectory(tools)
else()
  add_subdirectory(tools EXCLUDE_FROM_ALL)
endif()

if(BLOCKRUN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BLOCKRUN_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
# The fuzzers (BLOCKRUN_FUZZ), and in every build with tests a replay of their seeds and kept
# crashes as a ctest test.
add_subdirectory(fuzz)

if(BLOCKRUN_INSTALL)
  include(tools/cmake/install.cmake)
endif()
