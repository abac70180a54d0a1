# `cmake --install` puts the libraries, the public headers (under include/blockrun/, same layout
# as the source tree) and a package config, so another project can find_package(blockrun).
include(CMakePackageConfigHelpers)

install(TARGETS blockrun_engine blockrun_robot blockrun_pictures blockrun_blocks EXPORT blockrunTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS blockrun RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir engine pictures blocks)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/blockrun/${dir}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/blockrun.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/blockrun)
install(EXPORT blockrunTargets NAMESPACE blockrun:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blockrun)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/blockrunConfig.cmake.in
  ${PROJECT_BINARY_DIR}/blockrunConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blockrun)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/blockrunConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/blockrunConfig.cmake ${PROJECT_BINARY_DIR}/blockrunConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blockrun)
