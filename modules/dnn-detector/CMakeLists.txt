# dnn-detector: a COCO-trained network's evidence per segment (OpenCV's dnn module, CPU), as a
# library with no LCM (rgbd_dnn_detector), its node (rgbd_dnn_detector_node) and the program.
# The network file stays in ../shared/models (never committed; RGBD_DEFAULT_NETWORK, top
# CMakeLists.txt); the package installs it with its LICENSE.
add_library(rgbd_dnn_detector src/coco_network.cpp src/segment_evidence.cpp src/options.cpp)
target_include_directories(rgbd_dnn_detector PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_dnn_detector PUBLIC rgbd_core ${OpenCV_LIBS})
target_compile_definitions(rgbd_dnn_detector PRIVATE RGBD_DEFAULT_NETWORK="${RGBD_DEFAULT_NETWORK}")
if(NOT EXISTS ${RGBD_DEFAULT_NETWORK})
  message(WARNING "dnn-detector: no network at ${RGBD_DEFAULT_NETWORK}: dnn-detector needs --network, and the "
                  "default model is trained without the network's evidence")
endif()

add_library(rgbd_dnn_detector_node src/dnn_node.cpp)
target_link_libraries(rgbd_dnn_detector_node PUBLIC rgbd_dnn_detector rgbd_node PRIVATE spdlog::spdlog)

add_executable(dnn-detector src/main.cpp)
target_link_libraries(dnn-detector PRIVATE rgbd_dnn_detector_node spdlog::spdlog)

if(RGBD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_dnn_detector bench/bench_dnn_detector.cpp)
  target_link_libraries(bench_dnn_detector PRIVATE rgbd_dnn_detector benchmark::benchmark)
  target_compile_definitions(bench_dnn_detector PRIVATE RGBD_SHARED_DATA_DIR="${RGBD_SHARED_DATA_DIR}")
endif()
