# Table 1 and rgbd-eval (the evaluation module builds only with the pipeline and hog-detector).
if(NOT TARGET rgbd_evaluation)
  return()
endif()
rgbd_add_test(NAME evaluation_test
  SOURCES table1_test.cpp report_test.cpp eval_tool_test.cpp bands_test.cpp
  LIBS rgbd_evaluation
  TIMEOUT 120)
# The detector tests' synthetic images.
target_include_directories(evaluation_test PRIVATE ${CMAKE_SOURCE_DIR}/test/detector)
# The offline run against the processes over LCM (udpm in a private network namespace).
rgbd_add_test(NAME evaluation_pipeline_test
  SOURCES pipeline_equivalence_test.cpp
  LIBS rgbd_evaluation rgbd_pipeline PkgConfig::LCM yaml-cpp
  LABELS integration
  TIMEOUT 180)
foreach(p rgbd-synth kinect-capture cloud-filter segmenter hog-detector)
  if(TARGET ${p})
    add_dependencies(evaluation_pipeline_test ${p})
  endif()
endforeach()
