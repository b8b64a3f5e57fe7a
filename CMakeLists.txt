cmake_minimum_required(VERSION 3.18)
project(rgbd_detect VERSION 0.1.0 LANGUAGES C CXX)

# Object detection with RGB-D sensors after ARL-TN-0474, as LCM processes.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RGBD_BUILD_TESTS "Build the tests" ON)
option(RGBD_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(RGBD_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
option(RGBD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(RGBD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g -Wno-mismatched-tags)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RGBD_SANITIZE)
  # -fno-sanitize=vptr: GCC's vptr check fires on LCM's pointer-to-member call in
  # lcm-cpp-impl.hpp (cb_func) for every delivered message, with ASan silent: the
  # check misreads member-pointer calls (as in GCC bug 70035), it is not our object.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

# Every executable lands in build/bin, so scripts and tests find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(Dependencies)
include(LcmTypes)
include(InstallDirs)

# Where the shared real data lives (tests skip when it is absent).
set(RGBD_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real RGB-D data")
# Where the shared pretrained networks live (the network stage's evidence is off without them).
get_filename_component(shared_models "${CMAKE_SOURCE_DIR}/../shared/models" ABSOLUTE)
set(RGBD_SHARED_MODELS_DIR "${shared_models}" CACHE PATH "Folder of the shared pretrained networks")
# The network dnn-detector, rgbd-eval and the trainer use by default (YOLOX-Nano, Apache-2.0).
set(RGBD_DEFAULT_NETWORK "${RGBD_SHARED_MODELS_DIR}/yolox-nano/yolox_nano.onnx" CACHE FILEPATH
    "The network dnn-detector and the trainer use by default")

add_subdirectory(lcmtypes)
add_subdirectory(common)
if(RGBD_FUZZ)
  # Everything the fuzzers reach is in common/: build it instrumented, and nothing else.
  add_subdirectory(test/fuzz)
  return()
endif()
add_subdirectory(modules)

if(RGBD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# install() rules and the .deb (cpack): after every module, so that it finds their programs.
include(Install)
