# The network stage's library on the shared YOLOX-Nano (skips without ../shared/models).
rgbd_add_test(NAME dnn_detector_test
  SOURCES coco_network_test.cpp segment_evidence_test.cpp
  LIBS rgbd_dnn_detector
  TIMEOUT 120)

# The node over memq:// in process, and the program's bad inputs.
rgbd_add_test(NAME dnn_detector_node_test
  SOURCES dnn_node_test.cpp
  LIBS rgbd_dnn_detector_node PkgConfig::LCM
  TIMEOUT 120)
