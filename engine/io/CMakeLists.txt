# Files: CSV (one reader, one writer), MAT-files and the cache of data files read.
blockrun_library(blockrun_io LINK blockrun_engine)
# Only matfile.cpp includes matio.h, and it opens matio the first time a MAT-file is read or
# written: linked, matio and HDF5's forty libraries were loaded by every run.
blockrun_open_on_first_use(blockrun_io matfile.cpp BLOCKRUN_MATIO_LIBRARY matio
  INCLUDES ${MATIO_INCLUDE_DIRS} HINTS ${MATIO_LIBRARY_DIRS})
