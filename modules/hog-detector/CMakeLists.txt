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

# rgbd-train-detector learns the whitened-hog model from generated scenes (synth) and real
# composites (composite: the split) segmented by the offline pipeline: it needs those modules.
rgbd_modules_configured(have_training_parts ${RGBD_PIPELINE_MODULES} synth composite)
if(have_training_parts)
  # The trainer as a library (training/): it composes the detector, the pipeline and synth.
  add_library(rgbd_detector_training
    training/src/combiner_fit.cpp
    training/src/forest_fit.cpp
    training/src/trainer.cpp
    training/src/sources.cpp
    training/src/evaluate.cpp)
  target_include_directories(rgbd_detector_training PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/training/include)
  target_link_libraries(rgbd_detector_training PUBLIC rgbd_hog_detector rgbd_pipeline PRIVATE rgbd_synth rgbd_composite spdlog::spdlog)
  add_executable(rgbd-train-detector tools/rgbd_train_detector.cpp)
  target_link_libraries(rgbd-train-detector PRIVATE rgbd_detector_training rgbd_synth spdlog::spdlog)
  # rgbd-teach: a model of the user's own object from its photos (composites, training, check).
  add_executable(rgbd-teach tools/rgbd_teach.cpp)
  target_link_libraries(rgbd-teach PRIVATE rgbd_detector_training rgbd_composite spdlog::spdlog)
  # The default model, trained by the build: from the project's own generated scenes (template
  # seeds 11,12, calibration seeds 21,22,23, 8 frames per preset; the evaluation suite of
  # rgbd-synth --suite is seed 1) and, when the shared real data is there, from the train side
  # of config/composite.yaml's split: real backpack photos (templates, colour) and composites
  # of them in real frames (rgbd-composite seed 11 for templates and background, seed 21 for
  # calibration). The unseen side is never read here.
  set(share ${CMAKE_BINARY_DIR}/share/rgbd)
  set(default_model ${share}/whitened_hog_model.json)
  set(train_configs ${CMAKE_SOURCE_DIR}/config/cloud-filter.yaml ${CMAKE_SOURCE_DIR}/config/segmenter.yaml)
  set(real_args "")
  set(real_steps "")
  set(real_depends "")
  if(TARGET rgbd-composite AND EXISTS ${RGBD_SHARED_DATA_DIR}/backpacks/instances.csv)
    set(split ${CMAKE_SOURCE_DIR}/config/composite.yaml)
    set(composite_args --split train --config ${split} --data-dir ${RGBD_SHARED_DATA_DIR})
    # Outside share/rgbd: the composites hold the shared data's photos, which are not installed.
    set(composites ${CMAKE_BINARY_DIR}/training)
    set(real_steps
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${composites}/composites-train-11 ${composites}/composites-train-21
      COMMAND ${CMAKE_COMMAND} -E make_directory ${composites}
      COMMAND rgbd-composite ${composite_args} --seed 11 --out ${composites}/composites-train-11 > ${composites}/composites.log
      COMMAND rgbd-composite ${composite_args} --seed 21 --out ${composites}/composites-train-21 >> ${composites}/composites.log)
    # The options were chosen on config/composite-validation.yaml (a split nested in the train
    # side), not on the unseen split: a real frame weighs 3 generated ones in the threshold
    # objective, a false positive costs 2 correct frames (docs/RESULTS.md, session 6: the most
    # validation frames found with no false positive there; generated empty rooms pay for it).
    # The forest combiner (--combiner forest) is not the default: better on the validation side,
    # worse on the unseen rooms (docs/RESULTS.md, session 7).
    set(real_args --split-config ${split} --data-dir ${RGBD_SHARED_DATA_DIR}
                  --real-templates ${composites}/composites-train-11 --real-calib ${composites}/composites-train-21
                  --real-frame-weight 3 --fp-weight 2)
    set(real_depends rgbd-composite ${split})
    message(STATUS "hog-detector: the default model learns from the real data in ${RGBD_SHARED_DATA_DIR} (train split)")
  else()
    message(WARNING "hog-detector: no real data at ${RGBD_SHARED_DATA_DIR} (or no rgbd-composite): the default "
                    "model is trained on generated scenes only and will not find real backpacks")
  endif()
  add_custom_command(OUTPUT ${default_model}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${share}
    ${real_steps}
    COMMAND rgbd-train-detector --out ${default_model}
            --filter-config ${CMAKE_SOURCE_DIR}/config/cloud-filter.yaml
            --segmenter-config ${CMAKE_SOURCE_DIR}/config/segmenter.yaml ${real_args}
    DEPENDS rgbd-train-detector ${train_configs} ${real_depends}
    COMMENT "Training the default whitened-hog model ${default_model}")
  add_custom_target(default-model ALL DEPENDS ${default_model})
else()
  message(STATUS "hog-detector: rgbd-train-detector and the default model skipped (need the pipeline, cloud-filter, segmenter, synth and composite modules)")
endif()
