# rgbd_synth: the virtual Kinect (no LCM inside) and the rgbd-synth program.
add_library(rgbd_synth
  src/generator.cpp
  src/scene_builder.cpp
  src/mesh_builders.cpp
  src/textures.cpp
  src/presets.cpp
  src/noise.cpp
  src/random.cpp)
target_include_directories(rgbd_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_synth PUBLIC rgbd_core)

if(EXISTS ${CMAKE_SOURCE_DIR}/common/include/rgbd/sequence_folder.hpp)
  set(RGBD_HAVE_SEQUENCE_FOLDER ON)
endif()

add_executable(rgbd-synth src/main.cpp)
target_link_libraries(rgbd-synth PRIVATE rgbd_synth rgbd_node spdlog::spdlog)

if(RGBD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_synth bench/bench_synth.cpp)
  target_link_libraries(bench_synth PRIVATE rgbd_synth benchmark::benchmark)
endif()
