# rgbd_core: plain data (camera model, codecs, config) with no LCM runtime.
add_library(rgbd_core
  src/camera_model.cpp
  src/compression.cpp
  src/detection_metrics.cpp
  src/drawing.cpp
  src/frame_codec.cpp
  src/message_validation.cpp
  src/label_codec.cpp
  src/segmentation.cpp
  src/detection.cpp
  src/network_evidence.cpp
  src/sequence_folder.cpp
  src/config.cpp)
target_include_directories(rgbd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_core PUBLIC rgbd_lcmtypes Eigen3::Eigen ${OpenCV_LIBS} CLI11::CLI11
                      PRIVATE yaml-cpp ZLIB::ZLIB PkgConfig::ZSTD)
target_include_directories(rgbd_core PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(rgbd_core PRIVATE RGBD_SOURCE_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config"
  RGBD_BUILD_DIR="${CMAKE_BINARY_DIR}" RGBD_INSTALLED_CONFIG_DIR="${RGBD_INSTALL_CONFIG_DIR}")

# rgbd_node: the LCM skeleton of every module's main.cpp.
add_library(rgbd_node src/lcm_node.cpp)
target_link_libraries(rgbd_node PUBLIC rgbd_core PkgConfig::LCM spdlog::spdlog Threads::Threads)

# rgbd_cloud_codec: FilteredCloud (PCL points) and its point_cloud_t codec, apart from
# rgbd_core so that only the stages that handle clouds need PCL.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
add_library(rgbd_cloud_codec src/cloud_codec.cpp)
target_link_libraries(rgbd_cloud_codec PUBLIC rgbd_core ${PCL_LIBRARIES})

# rgbd_pcd_io: PCD files as frames (loadPcdFrame), the one reader for capture and the offline tools.
add_library(rgbd_pcd_io src/pcd_frame.cpp)
target_link_libraries(rgbd_pcd_io PUBLIC rgbd_core PRIVATE ${PCL_LIBRARIES})
