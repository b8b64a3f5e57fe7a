file(GLOB RGBD_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
rgbd_add_lcmtypes(TARGET rgbd_lcmtypes JAR rgbd-lcmtypes FILES ${RGBD_LCM_FILES})
