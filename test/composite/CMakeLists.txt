find_package(PCL 1.13 REQUIRED COMPONENTS common io)
rgbd_add_test(NAME composite_test
  SOURCES composite_test.cpp real_data_test.cpp program_test.cpp
  LIBS rgbd_composite rgbd_capture ${PCL_LIBRARIES}
  LABELS unit
  TIMEOUT 300)
target_include_directories(composite_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
add_dependencies(composite_test rgbd-composite)
