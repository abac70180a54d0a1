# A program embedding blockrun: link the block library, add block types of its own, run diagrams.
# It finds blockrun in one of three ways (docs/embedding.md), with the same target name in each:
#   installed:   cmake --install build --prefix /tmp/blockrun
#                cmake -S examples/embed -B /tmp/embed -DCMAKE_PREFIX_PATH=/tmp/blockrun
#   build tree:  cmake -S examples/embed -B /tmp/embed -Dblockrun_DIR=$PWD/build
#   subdirectory (blockrun built again, inside this project):
#                cmake -S examples/embed -B /tmp/embed -DBLOCKRUN_SOURCE=$PWD
# then: cmake --build /tmp/embed && /tmp/embed/embed examples/embed/state.json
cmake_minimum_required(VERSION 3.22)
project(blockrun_embed LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(BLOCKRUN_SOURCE "" CACHE PATH "blockrun's source folder, to build it here with add_subdirectory (empty: find_package)")
if(BLOCKRUN_SOURCE)
  add_subdirectory(${BLOCKRUN_SOURCE} blockrun)
else()
  find_package(blockrun REQUIRED)
endif()

add_executable(embed main.cpp)
target_link_libraries(embed PRIVATE blockrun::blockrun_blocks)
target_compile_definitions(embed PRIVATE EMBED_DEFAULT_DIAGRAM="${CMAKE_CURRENT_SOURCE_DIR}/square.json")
