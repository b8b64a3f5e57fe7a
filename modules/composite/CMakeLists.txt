# composite: real backpacks pasted into real RGB-D frames (library rgbd_composite, no LCM)
# and the rgbd-composite tool. The library reads backgrounds through rgbd_capture.
add_library(rgbd_composite
  src/plane_fit.cpp
  src/cutout.cpp
  src/paste.cpp
  src/split.cpp
  src/sequence.cpp)
target_include_directories(rgbd_composite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# rgbd_synth: its Kinect noise model (disparity quantisation and noise, colour noise).
target_link_libraries(rgbd_composite PUBLIC rgbd_core PRIVATE rgbd_synth rgbd_capture yaml-cpp)

add_executable(rgbd-composite src/main.cpp src/contact_sheet.cpp)
target_link_libraries(rgbd-composite PRIVATE rgbd_composite)
