# The blockrun program (cli/), the Python module (python/); the rest of tools/ is scripts.
add_subdirectory(cli)
add_subdirectory(python)
