add_library(rgbd_pipeline_bench src/pipeline_bench.cpp)
target_include_directories(rgbd_pipeline_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_pipeline_bench PUBLIC nlohmann_json::nlohmann_json)

add_executable(rgbd-bench main.cpp)
target_link_libraries(rgbd-bench PRIVATE rgbd_pipeline_bench rgbd_launcher rgbd_node)
# The stages in the bench's own process (in_process.hpp), when their modules are built
# (segmenter's folder comes after this one: asked by name, not by target).
rgbd_modules_configured(stages_ok kinect-capture cloud-filter segmenter dnn-detector hog-detector)
if(stages_ok)
  add_library(rgbd_pipeline_bench_stages src/in_process.cpp)
  target_include_directories(rgbd_pipeline_bench_stages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(rgbd_pipeline_bench_stages PUBLIC rgbd_capture rgbd_cloud_filter rgbd_segmenter
                                                         rgbd_dnn_detector rgbd_hog_detector_node)
  target_link_libraries(rgbd-bench PRIVATE rgbd_pipeline_bench_stages)
  target_compile_definitions(rgbd-bench PRIVATE RGBD_BENCH_IN_PROCESS=1)
endif()
