rgbd_add_test(NAME viewer_test SOURCES render_test.cpp LIBS rgbd_viewer LABELS unit)
rgbd_add_test(NAME viewer_node_test SOURCES viewer_node_test.cpp LIBS rgbd_viewer_node LABELS unit)
rgbd_add_test(NAME viewer_program_test SOURCES viewer_program_test.cpp LIBS rgbd_node LABELS unit TIMEOUT 60)
