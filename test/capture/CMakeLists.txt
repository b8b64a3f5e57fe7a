find_package(PCL 1.13 REQUIRED COMPONENTS common io)
pkg_check_modules(OPENNI2_T REQUIRED IMPORTED_TARGET libopenni2)

# The readers on the real frames of ../shared/data, and their bad-input errors.
rgbd_add_test(NAME capture_sources_test SOURCES sources_test.cpp
  LIBS rgbd_capture rgbd_pcd_io ${PCL_LIBRARIES} LABELS unit TIMEOUT 120)
target_include_directories(capture_sources_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# The OpenNI2 code path on the DummyDevice driver: capture, record to .oni, play back.
rgbd_add_test(NAME capture_openni2_test SOURCES openni2_test.cpp
  LIBS rgbd_capture PkgConfig::OPENNI2_T LABELS unit TIMEOUT 120)

# The programs: rgbd-import -> log -> rgbd-export round trips, the node, bad input.
rgbd_add_test(NAME capture_tools_test SOURCES tools_test.cpp
  LIBS rgbd_capture rgbd_node LABELS integration TIMEOUT 180)
add_dependencies(capture_tools_test kinect-capture rgbd-import rgbd-export)

# Pacing on given times, and the node's CaptureLoop over memq:// on sources the test registers.
rgbd_add_test(NAME capture_loop_test SOURCES pacer_test.cpp capture_loop_test.cpp
  LIBS rgbd_capture_node LABELS unit TIMEOUT 60)
