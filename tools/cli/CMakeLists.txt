# blockrun: a thin program over the libraries (argument parsing and the commands).
add_executable(blockrun main.cpp sweep_command.cpp control_command.cpp stop_on_signals.cpp)
target_link_libraries(blockrun PRIVATE blockrun_blocks blockrun_analysis)
target_compile_options(blockrun PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(blockrun PRIVATE BLOCKRUN_VERSION="${PROJECT_VERSION}")
if(TARGET blockrun_mpi)
  target_link_libraries(blockrun PRIVATE blockrun_mpi)
  target_compile_definitions(blockrun PRIVATE BLOCKRUN_HAVE_MPI=1)
endif()
# The program sits at the top of the build tree (build/blockrun), where the README runs it.
set_target_properties(blockrun PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
