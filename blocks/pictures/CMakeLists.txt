# The pictures of a run and of a diagram: plots (gnuplot), the arm's animation (drawn here with
# cairo, its text through FreeType, encoded by giflib), the diagram drawing (Graphviz) and the
# report page. Knows the engine's types, no block.
blockrun_library(blockrun_pictures LINK blockrun_run Freetype::Freetype GIF::GIF)
# Only raster.cpp includes cairo's headers, and it opens cairo the first time a picture is drawn:
# linked, cairo and the X11 libraries it brings were loaded by every run.
blockrun_open_on_first_use(blockrun_pictures raster.cpp BLOCKRUN_CAIRO_LIBRARY cairo
  INCLUDES ${CAIRO_INCLUDE_DIRS} HINTS ${CAIRO_LIBRARY_DIRS})
# The report page's scripts, styles and vendored libraries (report/), embedded as string literals
# so blockrun writes a self-contained page without files or Node at run time.
set(REPORT_FILES vendor/three.min.js vendor/uPlot.iife.min.js vendor/uPlot.min.css report.js report.css)
list(TRANSFORM REPORT_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/report/)
string(REPLACE ";" "|" REPORT_FILES_ARG "${REPORT_FILES}")
set(REPORT_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp)
add_custom_command(OUTPUT ${REPORT_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DFILES=${REPORT_FILES_ARG} -DOUTPUT=${REPORT_ASSETS_CPP}
          -P ${PROJECT_SOURCE_DIR}/tools/cmake/embed_files.cmake
  DEPENDS ${REPORT_FILES} ${PROJECT_SOURCE_DIR}/tools/cmake/embed_files.cmake
  COMMENT "Embedding the report page's files" VERBATIM)
target_sources(blockrun_pictures PRIVATE ${REPORT_ASSETS_CPP})
set_source_files_properties(${REPORT_ASSETS_CPP} PROPERTIES
  COMPILE_OPTIONS "-Wno-overlength-strings" SKIP_PRECOMPILE_HEADERS ON SKIP_UNITY_BUILD_INCLUSION ON)
