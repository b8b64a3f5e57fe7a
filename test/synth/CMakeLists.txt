rgbd_add_test(NAME synth_test
  SOURCES synth_test.cpp noise_test.cpp program_test.cpp
  LIBS rgbd_synth rgbd_node
  LABELS unit
  TIMEOUT 120)
add_dependencies(synth_test rgbd-synth)
