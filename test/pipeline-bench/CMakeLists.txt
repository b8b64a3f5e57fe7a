rgbd_add_test(NAME pipeline_bench_test SOURCES pipeline_bench_test.cpp LIBS rgbd_pipeline_bench LABELS unit)
if(TARGET rgbd_pipeline_bench_stages)
  rgbd_add_test(NAME pipeline_bench_stages_test SOURCES in_process_test.cpp LIBS rgbd_pipeline_bench_stages LABELS unit)
endif()
