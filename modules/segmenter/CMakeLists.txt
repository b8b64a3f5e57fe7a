# segmenter: filtered cloud -> segments (report 3.2); rgbd_segmenter also holds
# FrameSegmenter, the whole offline pipeline (filter + segment) for one frame.
find_package(PCL 1.13 REQUIRED COMPONENTS common io search kdtree segmentation features filters)

add_library(rgbd_segmenter src/segmenter.cpp src/frame_segmenter.cpp)
target_include_directories(rgbd_segmenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_segmenter PUBLIC rgbd_cloud_filter rgbd_core)
