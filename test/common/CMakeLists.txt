rgbd_add_test(NAME common_test
  SOURCES camera_codec_test.cpp validation_test.cpp config_test.cpp sequence_folder_test.cpp
          detection_metrics_test.cpp frame_joiner_test.cpp
  LIBS rgbd_core
  LABELS unit)
rgbd_add_test(NAME lcm_node_test SOURCES lcm_node_test.cpp stage_runner_test.cpp LIBS rgbd_node LABELS unit)

