# The blockrun program (cli/), the Python module (python/), the programs' operator new over
# mimalloc (program_allocator/); the rest of tools/ is scripts.
if(TARGET mimalloc)
  add_subdirectory(program_allocator)
endif()
add_subdirectory(cli)
add_subdirectory(python)
