# `cmake --install` puts the libraries, the public headers (under include/blockrun/, same layout
# as the source tree) and a package config, so another project can find_package(blockrun). The
# build tree is such a package too (find_package(blockrun) with -Dblockrun_DIR=<build>): the same
# targets exported there, with the source tree's include root, beside the same blockrunConfig.cmake
# (docs/embedding.md).
include(CMakePackageConfigHelpers)

# Every library but blockrun_mpi (only the program uses it, and it would need MPI downstream).
set(installed_libraries ${BLOCKRUN_LIBRARIES})
list(REMOVE_ITEM installed_libraries blockrun_mpi)
install(TARGETS ${installed_libraries} EXPORT blockrunTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS blockrun RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir engine blocks)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/blockrun/${dir}
    FILES_MATCHING PATTERN "*.hpp" PATTERN "mpi" EXCLUDE PATTERN "report" EXCLUDE)
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/blocks/include/blockrun.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/blockrun)
install(EXPORT blockrunTargets NAMESPACE blockrun:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blockrun)
export(EXPORT blockrunTargets NAMESPACE blockrun:: FILE ${PROJECT_BINARY_DIR}/blockrunTargets.cmake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/tools/cmake/blockrunConfig.cmake.in
  ${PROJECT_BINARY_DIR}/blockrunConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blockrun)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/blockrunConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/blockrunConfig.cmake ${PROJECT_BINARY_DIR}/blockrunConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blockrun)
