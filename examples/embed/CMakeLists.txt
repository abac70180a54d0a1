# A program embedding blockrun: find the installed package, link the block library, add a block
# type of its own. Build it against an install prefix:
#   cmake --install build --prefix /tmp/blockrun
#   cmake -S examples/embed -B /tmp/embed -DCMAKE_PREFIX_PATH=/tmp/blockrun && cmake --build /tmp/embed
#   /tmp/embed/embed examples/embed/square.json
cmake_minimum_required(VERSION 3.22)
project(blockrun_embed LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(blockrun REQUIRED)

add_executable(embed main.cpp)
target_link_libraries(embed PRIVATE blockrun::blockrun_blocks)
target_compile_definitions(embed PRIVATE EMBED_DEFAULT_DIAGRAM="${CMAKE_CURRENT_SOURCE_DIR}/square.json")
