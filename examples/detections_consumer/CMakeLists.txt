# A program of your own that reads the pipeline's detections, built against the
# installed rgbd-detect package alone (the .deb, or cmake --install):
#   cmake -S . -B build [-DCMAKE_PREFIX_PATH=/where/it/is/installed/usr] && cmake --build build
cmake_minimum_required(VERSION 3.18)
project(detections_consumer LANGUAGES CXX)
find_package(rgbd_lcmtypes 0.1 REQUIRED)   # rgbd::lcmtypes: the message headers and LCM
add_executable(detections_consumer main.cpp)
target_link_libraries(detections_consumer PRIVATE rgbd::lcmtypes)
