# install() rules and an exported config, so that find_package(smf) works.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS smf EXPORT smfTargets)
install(EXPORT smfTargets NAMESPACE smf:: DESTINATION ${CMAKE_INSTALL_DATADIR}/smf/cmake)
configure_package_config_file(cmake/smfConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/smfConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/smf/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/smfConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/smfConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/smfConfigVersion.cmake
              cmake/smfDependencies.cmake
        DESTINATION ${CMAKE_INSTALL_DATADIR}/smf/cmake)
