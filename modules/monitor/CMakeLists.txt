add_library(rgbd_monitor src/channel_monitor.cpp)
target_include_directories(rgbd_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_monitor PUBLIC rgbd_core nlohmann_json::nlohmann_json)

add_executable(rgbd-monitor main.cpp)
target_link_libraries(rgbd-monitor PRIVATE rgbd_monitor rgbd_node)
