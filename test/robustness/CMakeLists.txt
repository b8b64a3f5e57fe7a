# Robustness of the whole pipeline: the real module processes over real udpm
# inside private network namespaces (they skip without root/unshare). Label
# integration (they stream at 30 Hz, so ctest runs them one at a time) and
# robustness (ctest -L robustness runs just these).
set(robustness_programs default-model default-prototype rgbd-launch rgbd-monitor rgbd-test-publisher rgbd-synth rgbd-viewer
  kinect-capture cloud-filter segmenter hog-detector)
foreach(name kill slow_detector replay_speed flood two_hosts)
  rgbd_add_test(NAME robustness_${name}_test SOURCES ${name}_test.cpp
    LIBS rgbd_core PkgConfig::LCM nlohmann_json::nlohmann_json LABELS integration robustness TIMEOUT 120)
  foreach(p ${robustness_programs})
    if(TARGET ${p})
      add_dependencies(robustness_${name}_test ${p})
    endif()
  endforeach()
endforeach()
