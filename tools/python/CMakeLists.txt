# The Python module, `import blockrun` (docs/python.md): the package folder build/python/blockrun/,
# the pybind11 extension _blockrun (a thin layer over the libraries) beside the Python layer
# (__init__.py: the exceptions, register, sweep, plot, to_pandas) and its type stubs. Built when
# Debian's pybind11-dev and python3-dev are there; not in the sanitizer builds (Python would need
# their runtime preloaded; CI's first pass builds and tests it), and not when blockrun is another
# project's subdirectory.
if(NOT BLOCKRUN_PYTHON OR BLOCKRUN_SANITIZED OR NOT PROJECT_IS_TOP_LEVEL)
  return()
endif()
# Debian's python3, whose numpy, pytest and matplotlib tools/install-deps.sh installs, rather than
# whichever python3 comes first on PATH; -DPython3_EXECUTABLE=... builds for another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "No Python module (import blockrun): apt-get install pybind11-dev python3-dev python3-numpy")
  return()
endif()

set(package_dir ${PROJECT_BINARY_DIR}/python/blockrun)
set(python_files blockrun/__init__.py blockrun/__init__.pyi blockrun/py.typed)
# NO_EXTRAS: no link-time optimisation of the whole library into the module (minutes on 2 cores
# for nothing measurable: the time is in the libraries' own code).
pybind11_add_module(blockrun_python MODULE NO_EXTRAS module.cpp python_block.cpp)
target_link_libraries(blockrun_python PRIVATE blockrun_blocks blockrun_analysis)
target_compile_options(blockrun_python PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(blockrun_python PRIVATE BLOCKRUN_VERSION="${PROJECT_VERSION}")
set_target_properties(blockrun_python PROPERTIES OUTPUT_NAME _blockrun LIBRARY_OUTPUT_DIRECTORY ${package_dir}
  UNITY_BUILD OFF)
# The Python layer beside it, copied whenever it changes.
set(python_sources)
set(python_copies)
foreach(file IN LISTS python_files)
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${package_dir}/${name}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  list(APPEND python_sources ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  list(APPEND python_copies ${package_dir}/${name})
endforeach()
add_custom_target(blockrun_python_files ALL DEPENDS ${python_copies})
add_dependencies(blockrun_python blockrun_python_files)
# tools/install-python.sh: `cmake --install build --component python --prefix <site-packages>`.
install(TARGETS blockrun_python LIBRARY DESTINATION blockrun COMPONENT python)
install(FILES ${python_sources} DESTINATION blockrun COMPONENT python)
set(BLOCKRUN_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "where `import blockrun` finds the built package")
set(BLOCKRUN_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the Python the module is built for")
