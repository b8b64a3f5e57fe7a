# Programs the integration tests run as real processes.
add_executable(rgbd-test-publisher rgbd_test_publisher.cpp)
target_link_libraries(rgbd-test-publisher PRIVATE rgbd_node rgbd_testing)
