# segmenter: filtered cloud -> segments (report 3.2). rgbd_segmenter reads FilteredCloud
# (common/'s rgbd_cloud_codec), not the cloud-filter library.
find_package(PCL 1.13 REQUIRED COMPONENTS common io search kdtree segmentation features filters)

add_library(rgbd_segmenter src/segmenter.cpp src/segment_common.cpp src/plane_removal.cpp
  src/grid_connect.cpp src/convex_merge.cpp src/paper_segmenter.cpp)
target_include_directories(rgbd_segmenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_segmenter PUBLIC rgbd_cloud_codec rgbd_core ${PCL_LIBRARIES})
target_sources(rgbd_segmenter PRIVATE src/segmentation_eval.cpp)

# PCL's own segmentations as comparators (eval, benchmarks).
add_library(rgbd_segment_comparators src/pcl_comparators.cpp)
target_include_directories(rgbd_segment_comparators PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_segment_comparators PUBLIC rgbd_core ${PCL_LIBRARIES})

add_executable(segmenter src/main.cpp)
target_link_libraries(segmenter PRIVATE rgbd_segmenter rgbd_node)

# The offline tools run the whole filter + segment of a frame: the pipeline module's library
# (configured before this folder, so if(TARGET) sees it).
if(NOT TARGET rgbd_pipeline)
  message(STATUS "segmenter: rgbd-segment, rgbd-segment-eval and segment-bench skipped (need the pipeline module)")
  return()
endif()
add_executable(rgbd-segment tools/rgbd_segment.cpp)
target_link_libraries(rgbd-segment PRIVATE rgbd_pipeline rgbd_pcd_io PkgConfig::LCM)

add_executable(rgbd-segment-eval tools/rgbd_segment_eval.cpp)
target_link_libraries(rgbd-segment-eval PRIVATE rgbd_pipeline rgbd_pcd_io rgbd_segment_comparators nlohmann_json::nlohmann_json)

if(RGBD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(segment-bench bench/segment_bench.cpp)
  target_link_libraries(segment-bench PRIVATE rgbd_pipeline rgbd_pcd_io rgbd_segment_comparators rgbd_synth benchmark::benchmark)
  target_compile_definitions(segment-bench PRIVATE RGBD_SHARED_DATA_DIR="${RGBD_SHARED_DATA_DIR}")
endif()
