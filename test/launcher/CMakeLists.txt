rgbd_add_test(NAME launcher_test SOURCES launcher_test.cpp LIBS rgbd_launcher rgbd_monitor nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 120)
add_dependencies(launcher_test rgbd-launch rgbd-monitor rgbd-test-publisher)
