# Table 1 and rgbd-eval (the evaluation module builds only with the segmenter and hog-detector).
if(NOT TARGET rgbd_evaluation)
  return()
endif()
rgbd_add_test(NAME evaluation_test
  SOURCES table1_test.cpp eval_tool_test.cpp
  LIBS rgbd_evaluation
  TIMEOUT 120)
# The detector tests' synthetic images.
target_include_directories(evaluation_test PRIVATE ${CMAKE_SOURCE_DIR}/test/detector)
