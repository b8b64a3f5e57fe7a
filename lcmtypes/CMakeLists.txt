file(GLOB RGBD_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
rgbd_add_lcmtypes(TARGET rgbd_lcmtypes JAR rgbd-lcmtypes FILES ${RGBD_LCM_FILES})

# Installed for other programs: the C++ headers (include/rgbd/*.hpp), the .lcm files,
# the jar for lcm-spy, and a CMake package, find_package(rgbd_lcmtypes), whose target
# rgbd::lcmtypes gives the headers and LCM (examples/detections_consumer uses it).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cpp/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${RGBD_LCM_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/rgbd/lcmtypes)
set(jar_dir ${CMAKE_INSTALL_DATADIR}/java)
if(RGBD_LCMTYPES_JAR)
  # Debian's Java policy: NAME-VERSION.jar, and NAME.jar a link to it.
  install(FILES ${RGBD_LCMTYPES_JAR} DESTINATION ${jar_dir} RENAME rgbd-lcmtypes-${PROJECT_VERSION}.jar)
  install(CODE "file(CREATE_LINK rgbd-lcmtypes-${PROJECT_VERSION}.jar
    \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${jar_dir}/rgbd-lcmtypes.jar\" SYMBOLIC)")
endif()
set(config_dir ${CMAKE_INSTALL_DATADIR}/cmake/rgbd_lcmtypes)
set(include_dir ${CMAKE_INSTALL_INCLUDEDIR})
configure_package_config_file(rgbd_lcmtypesConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/rgbd_lcmtypesConfig.cmake
  INSTALL_DESTINATION ${config_dir} PATH_VARS include_dir jar_dir)
# Headers only: any architecture; the messages change with the minor version while it is 0.x.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rgbd_lcmtypesConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rgbd_lcmtypesConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/rgbd_lcmtypesConfigVersion.cmake
        DESTINATION ${config_dir})
