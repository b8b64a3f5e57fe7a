# hog-detector: HOG matching of prototypes against segment images (report 3.3-3.4).
add_library(rgbd_hog_detector
  src/hog.cpp
  src/detector.cpp
  src/prototype.cpp
  src/options.cpp
  src/whitened.cpp)
target_include_directories(rgbd_hog_detector PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_hog_detector PUBLIC rgbd_core ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
# OpenMP-free Eigen: keep the node on one core.
target_compile_definitions(rgbd_hog_detector PUBLIC EIGEN_DONT_PARALLELIZE)

# The default prototype is rendered by the synth module's build (rgbd-synth --prototype-out).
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

# rgbd-train-detector learns the whitened-hog model from generated scenes (synth) segmented
# by the segmenter library, so it needs both modules in the build.
if(NOT RGBD_MODULES OR ("segmenter" IN_LIST RGBD_MODULES AND "synth" IN_LIST RGBD_MODULES))
  # The trainer as a library (training/): it composes the detector, the segmenter and synth.
  add_library(rgbd_detector_training
    training/src/combiner_fit.cpp
    training/src/trainer.cpp
    training/src/sources.cpp)
  target_include_directories(rgbd_detector_training PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/training/include)
  target_link_libraries(rgbd_detector_training PUBLIC rgbd_hog_detector rgbd_segmenter PRIVATE rgbd_synth spdlog::spdlog yaml-cpp)
  add_executable(rgbd-train-detector tools/rgbd_train_detector.cpp tools/train_evaluate.cpp)
  target_link_libraries(rgbd-train-detector PRIVATE rgbd_detector_training rgbd_synth spdlog::spdlog)
  # The default model: trained by the build from the project's own generated scenes
  # (template seeds 11,12, calibration seeds 21,22,23, 8 frames per preset; the evaluation
  # suite of rgbd-synth --suite is seed 1).
  set(default_model ${CMAKE_BINARY_DIR}/share/rgbd/whitened_hog_model.json)
  add_custom_command(OUTPUT ${default_model}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/rgbd
    COMMAND rgbd-train-detector --out ${default_model}
            --filter-config ${CMAKE_SOURCE_DIR}/config/cloud-filter.yaml
            --segmenter-config ${CMAKE_SOURCE_DIR}/config/segmenter.yaml
    DEPENDS rgbd-train-detector ${CMAKE_SOURCE_DIR}/config/cloud-filter.yaml ${CMAKE_SOURCE_DIR}/config/segmenter.yaml
    COMMENT "Training the default whitened-hog model ${default_model} on generated scenes")
  add_custom_target(default-model ALL DEPENDS ${default_model})
else()
  message(STATUS "hog-detector: rgbd-train-detector and the default model skipped (need the segmenter and synth modules)")
endif()
