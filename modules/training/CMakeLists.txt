# training: learns the whitened-hog model (the hog-detector stage's model file) from generated
# scenes (synth) and real composites (composite: the split), segmented by the offline pipeline.
# It composes those modules; the detector stage links none of it.
rgbd_modules_configured(have_parts ${RGBD_PIPELINE_MODULES} hog-detector dnn-detector synth composite)
if(NOT have_parts)
  message(STATUS "training: skipped, and with it rgbd-train-detector, rgbd-teach and the default model (needs the pipeline, cloud-filter, segmenter, hog-detector, dnn-detector, synth and composite modules)")
  return()
endif()

add_library(rgbd_detector_training
  src/combiner_fit.cpp
  src/forest_fit.cpp
  src/trainer.cpp
  src/trainer_calibration.cpp
  src/trainer_network.cpp
  src/sources.cpp
  src/evaluate.cpp)
target_include_directories(rgbd_detector_training PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_detector_training PUBLIC rgbd_hog_detector rgbd_pipeline rgbd_dnn_detector
                      PRIVATE rgbd_synth rgbd_composite spdlog::spdlog)

# rgbd-train-detector: the trainer's command line (the default model below) and --evaluate.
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
  message(STATUS "training: the default model learns from the real data in ${RGBD_SHARED_DATA_DIR} (train split)")
else()
  message(WARNING "training: no real data at ${RGBD_SHARED_DATA_DIR} (or no rgbd-composite): the default "
                  "model is trained on generated scenes only and will not find real backpacks")
endif()
# The network's terms (issue #32): the calibration frames get dnn-detector's evidence, made as
# config/dnn-detector.yaml says, when the network file is there (else a model without them).
set(network_args --dnn-config ${CMAKE_SOURCE_DIR}/config/dnn-detector.yaml)
set(network_depends ${CMAKE_SOURCE_DIR}/config/dnn-detector.yaml)
if(EXISTS ${RGBD_DEFAULT_NETWORK})
  list(APPEND network_args --network ${RGBD_DEFAULT_NETWORK})
  list(APPEND network_depends ${RGBD_DEFAULT_NETWORK})
endif()
add_custom_command(OUTPUT ${default_model}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${share}
  ${real_steps}
  COMMAND rgbd-train-detector --out ${default_model}
          --filter-config ${CMAKE_SOURCE_DIR}/config/cloud-filter.yaml
          --segmenter-config ${CMAKE_SOURCE_DIR}/config/segmenter.yaml ${real_args} ${network_args}
  DEPENDS rgbd-train-detector ${train_configs} ${real_depends} ${network_depends}
  COMMENT "Training the default whitened-hog model ${default_model}")
add_custom_target(default-model ALL DEPENDS ${default_model})
