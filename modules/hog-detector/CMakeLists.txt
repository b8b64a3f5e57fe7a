# hog-detector: HOG matching of prototypes against segment images (report 3.3-3.4).
add_library(rgbd_hog_detector
  src/hog.cpp
  src/detector.cpp
  src/prototype.cpp
  src/options.cpp
  src/whitened_model.cpp
  src/background_stats.cpp
  src/whitened_scorer.cpp
  src/segment_forest.cpp)
target_include_directories(rgbd_hog_detector PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_hog_detector PUBLIC rgbd_core ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
# OpenMP-free Eigen: keep the node on one core.
target_compile_definitions(rgbd_hog_detector PUBLIC EIGEN_DONT_PARALLELIZE)

# The default prototype is rendered by the synth module's build (rgbd-synth --prototype-out), the
# default model trained by the training module's (rgbd-train-detector, target default-model).
target_compile_definitions(rgbd_hog_detector PRIVATE
  RGBD_DEFAULT_PROTOTYPE="${CMAKE_BINARY_DIR}/share/rgbd/prototype_backpack.png"
  RGBD_DEFAULT_MODEL="${CMAKE_BINARY_DIR}/share/rgbd/whitened_hog_model.json")

# rgbd_hog_detector_node: the node (DetectorNode) on LcmNode, for the program and its tests.
add_library(rgbd_hog_detector_node src/detector_node.cpp)
target_link_libraries(rgbd_hog_detector_node PUBLIC rgbd_hog_detector rgbd_node PRIVATE spdlog::spdlog)

add_executable(hog-detector src/main.cpp)
target_link_libraries(hog-detector PRIVATE rgbd_hog_detector_node)

if(RGBD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_hog_detector bench/bench_hog_detector.cpp)
  target_link_libraries(bench_hog_detector PRIVATE rgbd_hog_detector benchmark::benchmark)
  target_compile_definitions(bench_hog_detector PRIVATE RGBD_SHARED_DATA_DIR="${RGBD_SHARED_DATA_DIR}")
endif()
