# evaluation: the report's Table 1 (section 4) and its reports, offline.
# rgbd-eval runs the offline pipeline (filter + segment) and the detector library in one
# process, so this module needs both in the build.
rgbd_modules_configured(have_parts ${RGBD_PIPELINE_MODULES} hog-detector dnn-detector)
if(NOT have_parts)
  message(STATUS "evaluation: skipped (needs the pipeline, cloud-filter, segmenter, hog-detector and dnn-detector modules)")
  return()
endif()

add_library(rgbd_evaluation src/table1.cpp src/report.cpp src/bands.cpp)
target_include_directories(rgbd_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_evaluation PUBLIC rgbd_core rgbd_hog_detector nlohmann_json::nlohmann_json)

add_executable(rgbd-eval tools/rgbd_eval.cpp)
target_link_libraries(rgbd-eval PRIVATE rgbd_evaluation rgbd_hog_detector rgbd_dnn_detector rgbd_pipeline spdlog::spdlog)
