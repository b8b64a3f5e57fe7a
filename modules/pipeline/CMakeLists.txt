# pipeline: the offline pipeline of one frame (FrameSegmenter: cloud-filter then segmenter, as the
# two nodes run it over LCM), for rgbd-eval, the trainer, the segmentation tools here and the tests.
# It composes the two stage libraries, which depend on common/ alone.
rgbd_modules_configured(have_stages cloud-filter segmenter)
if(NOT have_stages)
  message(STATUS "pipeline: skipped (needs the cloud-filter and segmenter modules)")
  return()
endif()

add_library(rgbd_pipeline src/frame_segmenter.cpp)
target_include_directories(rgbd_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_pipeline PUBLIC rgbd_cloud_filter rgbd_segmenter rgbd_core)

# The segmentation tools compose the stages too: filter + segment of a frame, scored against
# ground truth and PCL's comparators (rgbd_segment_comparators, the segmenter module's).
add_executable(rgbd-segment tools/rgbd_segment.cpp)
target_link_libraries(rgbd-segment PRIVATE rgbd_pipeline rgbd_pcd_io PkgConfig::LCM)

add_executable(rgbd-segment-eval tools/rgbd_segment_eval.cpp)
target_link_libraries(rgbd-segment-eval PRIVATE rgbd_pipeline rgbd_pcd_io rgbd_segment_comparators nlohmann_json::nlohmann_json)

if(RGBD_BUILD_BENCHMARKS)
  # It also times the fast filter on generated scenes: it needs the synth module.
  rgbd_modules_configured(have_synth synth)
  if(have_synth)
    find_package(benchmark REQUIRED)
    add_executable(segment-bench bench/segment_bench.cpp)
    target_link_libraries(segment-bench PRIVATE rgbd_pipeline rgbd_pcd_io rgbd_segment_comparators rgbd_synth benchmark::benchmark)
    target_compile_definitions(segment-bench PRIVATE RGBD_SHARED_DATA_DIR="${RGBD_SHARED_DATA_DIR}")
  else()
    message(STATUS "pipeline: segment-bench skipped (needs the synth module)")
  endif()
endif()
