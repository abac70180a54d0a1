find_package(benchmark REQUIRED)

file(GLOB BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(source IN LISTS BENCHMARK_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE blockrun_blocks blockrun_analysis blockrun_testing benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE BLOCKRUN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# It writes its MAT-files with matio directly.
target_link_libraries(matfile_benchmark PRIVATE PkgConfig::MATIO)
# A program of its own, timed as a whole process against blockrun's (farm-bench; benchmarks/README.md).
add_executable(closed_form_arm ${CMAKE_CURRENT_SOURCE_DIR}/closed_form_arm.cpp)
