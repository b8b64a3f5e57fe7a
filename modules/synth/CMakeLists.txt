# rgbd_synth: the virtual Kinect (no LCM inside) and the rgbd-synth program.
add_library(rgbd_synth
  src/generator.cpp
  src/shading.cpp
  src/scene_builder.cpp
  src/bag_mesh.cpp
  src/mesh_builders.cpp
  src/textures.cpp
  src/presets.cpp
  src/noise.cpp
  src/random.cpp)
target_include_directories(rgbd_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rgbd_synth PUBLIC rgbd_core)

add_executable(rgbd-synth src/main.cpp)
target_link_libraries(rgbd-synth PRIVATE rgbd_synth rgbd_node spdlog::spdlog)

if(RGBD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_synth bench/bench_synth.cpp)
  target_link_libraries(bench_synth PRIVATE rgbd_synth benchmark::benchmark)
endif()

# The per-pixel loops use floor/round a lot (SSE4.1 has instructions for them: x86-64-v2, every
# x86-64 CPU since ~2009), and the shading and noise passes are written to vectorise: when the
# machine that builds can run x86-64-v3 (AVX2, since ~2013), they are built for it, 8 floats a
# step. -ffp-contract=off keeps FMA out, so every build renders the same bytes. Other
# architectures build with the defaults.
include(CheckCXXCompilerFlag)
include(CheckCXXSourceRuns)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(CMAKE_REQUIRED_FLAGS -march=x86-64-v3)
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }"
                        RGBD_SYNTH_HOST_RUNS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  check_cxx_compiler_flag(-march=x86-64-v2 RGBD_SYNTH_HAVE_X86_64_V2)
  if(RGBD_SYNTH_HOST_RUNS_X86_64_V3)
    target_compile_options(rgbd_synth PRIVATE -march=x86-64-v3 -ffp-contract=off)
  elseif(RGBD_SYNTH_HAVE_X86_64_V2)
    target_compile_options(rgbd_synth PRIVATE -march=x86-64-v2)
  endif()
endif()
# No code here reads floating-point exception flags or errno: saying so lets the shading loops
# vectorise (a select over a division, std::sqrt without its errno branch). Results are unchanged.
target_compile_options(rgbd_synth PRIVATE -fno-trapping-math -fno-math-errno)

# The project's default detector prototype: a bag of its own generated scenes
# (the repository ships no photos). hog-detector falls back to it.
set(default_prototype ${CMAKE_BINARY_DIR}/share/rgbd/prototype_backpack.png)
add_custom_command(OUTPUT ${default_prototype}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/rgbd
  COMMAND rgbd-synth --prototype-out ${default_prototype}
  DEPENDS rgbd-synth
  COMMENT "Rendering the default prototype ${default_prototype}")
add_custom_target(default-prototype ALL DEPENDS ${default_prototype})
