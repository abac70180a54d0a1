cmake_minimum_required(VERSION 3.22)
project(blockrun VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BLOCKRUN_TESTS "Build the tests" ON)
option(BLOCKRUN_BENCHMARKS "Build the benchmarks (benchmarks/README.md)" OFF)
option(BLOCKRUN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(BLOCKRUN_FUZZ "Also build the libFuzzer targets of fuzz/ (clang only; implies BLOCKRUN_SANITIZE; fuzz/README.md)" OFF)
option(BLOCKRUN_SANITIZE_THREAD "Build with -fsanitize=thread (clang or gcc; not with BLOCKRUN_SANITIZE or BLOCKRUN_FUZZ)" OFF)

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
# URDF robots (spec 5.1): urdfdom, the parser ROS uses, and tinyxml2 for the lines of the file.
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

# Every library source sits next to its header; the include root is the repository root
# ("engine/block.hpp", "blocks/math/gain.hpp"), and the same layout is installed under
# include/blockrun/.
function(blockrun_library target)
  cmake_parse_arguments(ARG "" "" "DIRS;LINK" ${ARGN})
  set(sources)
  foreach(dir IN LISTS ARG_DIRS)
    file(GLOB_RECURSE found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  if(NOT sources)  # a library whose folder is still empty
    set(sources ${CMAKE_CURRENT_BINARY_DIR}/${target}_empty.cpp)
    file(WRITE ${sources} "")
  endif()
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/blockrun>)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  target_link_libraries(${target} PUBLIC ${ARG_LINK})
  target_precompile_headers(${target} PRIVATE ${BLOCKRUN_PCH})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${target})
endfunction()

# The engine: signals, blocks, registry, loading, compiling, running, logging. Knows no block.
# Threads: the pictures a run's sinks draw at its end are made side by side (engine/simulator.cpp).
find_package(Threads REQUIRED)
blockrun_library(blockrun_engine DIRS engine LINK Eigen3::Eigen nlohmann_json::nlohmann_json muparser::muparser ${BLOCKRUN_SUNDIALS} Threads::Threads)
# Only engine/matfile.cpp includes matio.h, and it opens the library itself (dlopen) the first
# time a MAT-file is read or written: linked, matio and HDF5's forty libraries were loaded by every
# run. Its headers stay private; the path is that of the library pkg-config found.
find_library(BLOCKRUN_MATIO_LIBRARY NAMES matio HINTS ${MATIO_LIBRARY_DIRS} REQUIRED)
get_filename_component(BLOCKRUN_MATIO_LIBRARY_REAL "${BLOCKRUN_MATIO_LIBRARY}" REALPATH)
target_include_directories(blockrun_engine PRIVATE ${MATIO_INCLUDE_DIRS})
set_property(SOURCE engine/matfile.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             BLOCKRUN_MATIO_LIBRARY="${BLOCKRUN_MATIO_LIBRARY_REAL}")
target_link_libraries(blockrun_engine PRIVATE ${CMAKE_DL_LIBS})
# The robot model and its algorithms (DH, kinematics, dynamics): a plain library, no blocks.
blockrun_library(blockrun_robot DIRS blocks/robotics/model LINK blockrun_engine urdfdom::urdfdom_model tinyxml2::tinyxml2)
# kinematics.cpp alone takes a minute to compile: in a batch it would be the build's long pole.
set_target_properties(blockrun_robot PROPERTIES UNITY_BUILD OFF)
# The pictures of a run and of a diagram (pictures/): plots (gnuplot), the arm's animation (drawn
# here: FreeType for its text, Debian's libfreetype-dev), the diagram drawing (Graphviz) and the
# report page. Knows the engine's types, no block.
find_package(Freetype REQUIRED)
blockrun_library(blockrun_pictures DIRS pictures LINK blockrun_engine Freetype::Freetype)
# The block library, a folder per family.
file(GLOB_RECURSE BLOCK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/blocks/*.cpp)
list(FILTER BLOCK_SOURCES EXCLUDE REGEX "/blocks/robotics/model/")
add_library(blockrun_blocks STATIC ${BLOCK_SOURCES})
target_include_directories(blockrun_blocks PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/blockrun>)
target_compile_options(blockrun_blocks PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(blockrun_blocks PUBLIC blockrun_engine blockrun_robot blockrun_pictures)
target_precompile_headers(blockrun_blocks PRIVATE ${BLOCKRUN_PCH})
set_target_properties(blockrun_blocks PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The report page's scripts, styles and vendored libraries (tools/report/), embedded as string
# literals so blockrun writes a self-contained page without files or Node at run time.
set(REPORT_FILES vendor/three.min.js vendor/uPlot.iife.min.js vendor/uPlot.min.css report.js report.css)
list(TRANSFORM REPORT_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/tools/report/)
string(REPLACE ";" "|" REPORT_FILES_ARG "${REPORT_FILES}")
set(REPORT_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp)
add_custom_command(OUTPUT ${REPORT_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DFILES=${REPORT_FILES_ARG} -DOUTPUT=${REPORT_ASSETS_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${REPORT_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the report page's files" VERBATIM)
target_sources(blockrun_pictures PRIVATE ${REPORT_ASSETS_CPP})
set_source_files_properties(${REPORT_ASSETS_CPP} PROPERTIES
  COMPILE_OPTIONS "-Wno-overlength-strings" SKIP_PRECOMPILE_HEADERS ON SKIP_UNITY_BUILD_INCLUSION ON)

add_executable(blockrun tools/blockrun.cpp tools/sweep_command.cpp)
target_link_libraries(blockrun PRIVATE blockrun_blocks)
target_compile_options(blockrun PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(blockrun PRIVATE BLOCKRUN_VERSION="${PROJECT_VERSION}")  # blockrun --version
# Sweeps across machines (`mpirun -np P blockrun sweep`, spec 7): Debian's Open MPI
# (libopenmpi-dev, openmpi-bin), because it is what clusters run. Only blockrun and mpi/ link it;
# a plain `blockrun` or `blockrun sweep` never initialises it. -DBLOCKRUN_MPI=OFF builds without.
option(BLOCKRUN_MPI "Build blockrun sweep with MPI (mpirun -np P blockrun sweep ...)" ON)
if(BLOCKRUN_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # MPI's C API from C++, without the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    blockrun_library(blockrun_mpi DIRS mpi LINK blockrun_engine MPI::MPI_CXX)
    target_link_libraries(blockrun PRIVATE blockrun_mpi)
    target_compile_definitions(blockrun PRIVATE BLOCKRUN_HAVE_MPI=1)
  else()
    message(WARNING "MPI not found: blockrun sweep runs on one machine only (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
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

include(cmake/install.cmake)
