# evaluation: the report's Table 1 (section 4) and its reports, offline.
# rgbd-eval runs the segmenter and the detector libraries in one process, so this
# module needs both in the build.
if(RGBD_MODULES AND NOT "segmenter" IN_LIST RGBD_MODULES)
  message(STATUS "evaluation: skipped (needs the segmenter module)")
  return()
endif()
if(RGBD_MODULES AND NOT "hog-detector" IN_LIST RGBD_MODULES)
  message(STATUS "evaluation: skipped (needs the hog-detector module)")
  return()
endif()

add_library(rgbd_evaluation src/table1.cpp src/report.cpp)
target_include_directories(rgbd_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_evaluation PUBLIC rgbd_core rgbd_hog_detector nlohmann_json::nlohmann_json)

add_executable(rgbd-eval tools/rgbd_eval.cpp)
target_link_libraries(rgbd-eval PRIVATE rgbd_evaluation rgbd_hog_detector rgbd_segmenter spdlog::spdlog)
