# Files: CSV (one reader, one writer), MAT-files and the cache of data files read.
blockrun_library(blockrun_io LINK blockrun_engine)
# Only matfile.cpp includes matio.h, and it opens the library itself (dlopen) the first time a
# MAT-file is read or written: linked, matio and HDF5's forty libraries were loaded by every run.
# Its headers stay private; the path is that of the library pkg-config found.
find_library(BLOCKRUN_MATIO_LIBRARY NAMES matio HINTS ${MATIO_LIBRARY_DIRS} REQUIRED)
get_filename_component(BLOCKRUN_MATIO_LIBRARY_REAL "${BLOCKRUN_MATIO_LIBRARY}" REALPATH)
target_include_directories(blockrun_io PRIVATE ${MATIO_INCLUDE_DIRS})
set_property(SOURCE matfile.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             BLOCKRUN_MATIO_LIBRARY="${BLOCKRUN_MATIO_LIBRARY_REAL}")
target_link_libraries(blockrun_io PRIVATE ${CMAKE_DL_LIBS})
