# segmenter: filtered cloud -> segments (report 3.2). rgbd_segmenter reads FilteredCloud
# (common/'s rgbd_cloud_codec), not the cloud-filter library.
find_package(PCL 1.13 REQUIRED COMPONENTS common io search kdtree segmentation features filters)

add_library(rgbd_segmenter src/segmenter.cpp src/segment_common.cpp src/plane_removal.cpp
  src/grid_connect.cpp src/convex_merge.cpp src/paper_segmenter.cpp)
target_include_directories(rgbd_segmenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_segmenter PUBLIC rgbd_cloud_codec rgbd_core ${PCL_LIBRARIES})
target_sources(rgbd_segmenter PRIVATE src/segmentation_eval.cpp)

# PCL's own segmentations as comparators, for rgbd-segment-eval and segment-bench (modules/pipeline).
add_library(rgbd_segment_comparators src/pcl_comparators.cpp)
target_include_directories(rgbd_segment_comparators PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_segment_comparators PUBLIC rgbd_core ${PCL_LIBRARIES})

add_executable(segmenter src/main.cpp)
target_link_libraries(segmenter PRIVATE rgbd_segmenter rgbd_node)
