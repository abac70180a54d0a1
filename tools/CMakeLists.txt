# The blockrun program (cli/); the rest of tools/ is scripts.
add_subdirectory(cli)
