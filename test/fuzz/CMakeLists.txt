# libFuzzer targets (clang only): configure a separate build with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DRGBD_FUZZ=ON
# (scripts/fuzz.sh does it and runs each target for a while).
foreach(target fuzz_messages fuzz_sequence_folder fuzz_config)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rgbd_core)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
