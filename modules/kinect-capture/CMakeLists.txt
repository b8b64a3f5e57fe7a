# kinect-capture: the sources of RGB-D frames (library rgbd_capture, no LCM),
# the kinect-capture node, and the offline tools rgbd-import / rgbd-export.
pkg_check_modules(OPENNI2 REQUIRED IMPORTED_TARGET libopenni2)
pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)
find_library(FREENECT_SYNC_LIB freenect_sync REQUIRED)

add_library(rgbd_capture
  src/frame_source.cpp
  src/file_sources.cpp
  src/openni2_source.cpp
  src/oni_records.cpp
  src/freenect_source.cpp
  src/encoding_options.cpp
  src/synthetic_source.cpp
  src/pacer.cpp)
target_include_directories(rgbd_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_capture PUBLIC rgbd_core
  PRIVATE rgbd_synth rgbd_pcd_io PkgConfig::OPENNI2 PkgConfig::FREENECT ${FREENECT_SYNC_LIB} spdlog::spdlog)

# rgbd_capture_node: the node's loop (CaptureLoop) on LcmNode, for the program and its tests.
add_library(rgbd_capture_node src/capture_loop.cpp)
target_link_libraries(rgbd_capture_node PUBLIC rgbd_capture rgbd_node PRIVATE spdlog::spdlog)

add_executable(kinect-capture src/main.cpp)
target_link_libraries(kinect-capture PRIVATE rgbd_capture_node)

add_executable(rgbd-import tools/rgbd_import.cpp)
target_link_libraries(rgbd-import PRIVATE rgbd_capture rgbd_node)

add_executable(rgbd-export tools/rgbd_export.cpp)
target_link_libraries(rgbd-export PRIVATE rgbd_capture rgbd_node)

if(RGBD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench-capture-encoding bench/encoding_bench.cpp)
  target_link_libraries(bench-capture-encoding PRIVATE rgbd_node benchmark::benchmark)
  target_compile_definitions(bench-capture-encoding PRIVATE RGBD_SHARED_DATA_DIR="${RGBD_SHARED_DATA_DIR}")
endif()

add_executable(rgbd-oni tools/rgbd_oni.cpp)
target_link_libraries(rgbd-oni PRIVATE rgbd_capture)
