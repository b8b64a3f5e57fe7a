rgbd_add_test(NAME common_test
  SOURCES camera_codec_test.cpp validation_test.cpp config_test.cpp sequence_folder_test.cpp
          detection_metrics_test.cpp frame_joiner_test.cpp
  LIBS rgbd_core
  LABELS unit)
rgbd_add_test(NAME lcm_node_test SOURCES lcm_node_test.cpp stage_runner_test.cpp LIBS rgbd_node LABELS unit)

# Every program's defaults against its config/<module>.yaml (programs not built are skipped).
rgbd_add_test(NAME config_defaults_test SOURCES config_defaults_test.cpp LIBS yaml-cpp LABELS unit TIMEOUT 60)
foreach(program kinect-capture cloud-filter segmenter hog-detector rgbd-viewer)
  if(TARGET ${program})
    add_dependencies(config_defaults_test ${program})
  endif()
endforeach()
