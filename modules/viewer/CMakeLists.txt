# rgbd-viewer: software-rendered pictures of frames, segments and detections (report Figures 1 and 3).
# rgbd_viewer has no LCM (rendering); rgbd_viewer_node wires it to LcmNode for the node and its tests.
add_library(rgbd_viewer src/render.cpp)
target_include_directories(rgbd_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_viewer PUBLIC rgbd_core)

add_library(rgbd_viewer_node src/viewer_node.cpp)
target_link_libraries(rgbd_viewer_node PUBLIC rgbd_viewer rgbd_node)

add_executable(rgbd-viewer src/main.cpp)
target_link_libraries(rgbd-viewer PRIVATE rgbd_viewer_node)

if(RGBD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(viewer-bench bench/viewer_bench.cpp)
  target_link_libraries(viewer-bench PRIVATE rgbd_viewer benchmark::benchmark)
  target_compile_definitions(viewer-bench PRIVATE RGBD_SHARED_DATA_DIR="${RGBD_SHARED_DATA_DIR}")
endif()
