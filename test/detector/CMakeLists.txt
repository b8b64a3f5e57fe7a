rgbd_add_test(NAME hog_detector_test
  SOURCES hog_test.cpp detector_test.cpp joiner_test.cpp evaluation_test.cpp
  LIBS rgbd_hog_detector
  TIMEOUT 120)
