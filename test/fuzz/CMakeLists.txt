# libFuzzer targets (clang only): configure a separate build with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DRGBD_FUZZ=ON
# (scripts/fuzz.sh does it and runs each target for a while). Only common/ is
# built in that configuration; the two targets below compile the launcher's
# pipeline loader and the monitor's classifier from their sources.
foreach(target fuzz_messages fuzz_sequence_folder fuzz_config)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rgbd_core)
endforeach()

add_executable(fuzz_pipeline_config fuzz_pipeline_config.cpp ${CMAKE_SOURCE_DIR}/modules/launcher/src/pipeline_config.cpp)
target_include_directories(fuzz_pipeline_config PRIVATE ${CMAKE_SOURCE_DIR}/modules/launcher/include)
target_link_libraries(fuzz_pipeline_config PRIVATE rgbd_core yaml-cpp)

add_executable(fuzz_channel_monitor fuzz_channel_monitor.cpp ${CMAKE_SOURCE_DIR}/modules/monitor/src/channel_monitor.cpp)
target_include_directories(fuzz_channel_monitor PRIVATE ${CMAKE_SOURCE_DIR}/modules/monitor/include)
target_link_libraries(fuzz_channel_monitor PRIVATE rgbd_core nlohmann_json::nlohmann_json)

foreach(target fuzz_messages fuzz_sequence_folder fuzz_config fuzz_pipeline_config fuzz_channel_monitor)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
