# Tests of cloud-filter, segmenter and the offline pipeline that joins them (report 3.1-3.2).
if(NOT TARGET rgbd_pipeline)
  message(STATUS "test/segmentation: rgbd_pipeline not built (RGBD_MODULES); skipped")
  return()
endif()
rgbd_add_test(NAME segmentation_test
  SOURCES disjoint_sets_test.cpp synthetic_scene_test.cpp bad_input_test.cpp mosd_test.cpp conversion_test.cpp
          tool_test.cpp node_test.cpp latest_worker_test.cpp depth_adaptive_test.cpp convexity_test.cpp
          label_upsampling_test.cpp
  LIBS rgbd_pipeline rgbd_pcd_io PkgConfig::LCM
  LABELS segmentation
  TIMEOUT 120)
if(TARGET rgbd_synth)
  rgbd_add_test(NAME segmentation_generated_test SOURCES leaning_bag_test.cpp
    LIBS rgbd_pipeline rgbd_synth LABELS segmentation TIMEOUT 120)
endif()
