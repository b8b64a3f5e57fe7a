add_library(rgbd_launcher src/pipeline_config.cpp src/supervisor.cpp src/private_network.cpp)
target_include_directories(rgbd_launcher PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_launcher PUBLIC rgbd_core PRIVATE yaml-cpp)

add_executable(rgbd-launch main.cpp)
target_link_libraries(rgbd-launch PRIVATE rgbd_launcher rgbd_monitor rgbd_node)
