# Real processes over real udpm multicast inside a private network namespace.
rgbd_add_test(NAME lcm_integration_test SOURCES lcm_integration_test.cpp
  LIBS rgbd_node nlohmann_json::nlohmann_json LABELS integration TIMEOUT 240)
add_dependencies(lcm_integration_test rgbd-monitor rgbd-test-publisher rgbd-lcmtypes)
