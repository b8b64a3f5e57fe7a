# pipeline: the offline pipeline of one frame (FrameSegmenter: cloud-filter then segmenter, as the
# two nodes run it over LCM), for rgbd-eval, the trainer, rgbd-segment and the tests. It composes
# the two stage libraries, which depend on common/ alone.
rgbd_modules_configured(have_stages cloud-filter segmenter)
if(NOT have_stages)
  message(STATUS "pipeline: skipped (needs the cloud-filter and segmenter modules)")
  return()
endif()

add_library(rgbd_pipeline src/frame_segmenter.cpp)
target_include_directories(rgbd_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_pipeline PUBLIC rgbd_cloud_filter rgbd_segmenter rgbd_core)
