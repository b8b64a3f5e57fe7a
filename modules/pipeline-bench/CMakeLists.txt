add_library(rgbd_pipeline_bench src/pipeline_bench.cpp)
target_include_directories(rgbd_pipeline_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_pipeline_bench PUBLIC nlohmann_json::nlohmann_json)

add_executable(rgbd-bench main.cpp)
target_link_libraries(rgbd-bench PRIVATE rgbd_pipeline_bench rgbd_launcher rgbd_node)
