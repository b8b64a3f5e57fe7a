rgbd_add_test(NAME hog_detector_test
  SOURCES hog_test.cpp detector_test.cpp whitened_test.cpp network_term_test.cpp segment_forest_test.cpp
  LIBS rgbd_hog_detector
  TIMEOUT 120)

# DetectorNode over memq://, and the program over udpm in a private network namespace (skips without one).
rgbd_add_test(NAME hog_detector_node_test
  SOURCES node_test.cpp evidence_join_test.cpp
  LIBS rgbd_hog_detector_node PkgConfig::LCM
  LABELS integration
  TIMEOUT 60)

# The trainer's library (modules/training; built when that module is).
if(TARGET rgbd_detector_training)
  rgbd_add_test(NAME detector_training_test
    SOURCES training_test.cpp
    LIBS rgbd_detector_training
    TIMEOUT 120)
endif()

# rgbd-teach, run as a program on the shared data's prototype photo (skips without the data).
if(TARGET rgbd-teach)
  rgbd_add_test(NAME rgbd_teach_test
    SOURCES teach_test.cpp
    LIBS rgbd_core
    TIMEOUT 400)
endif()
