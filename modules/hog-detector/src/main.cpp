// hog-detector: joins RGBD_FRAME and RGBD_SEGMENTS of the same frame and
// publishes the HOG detections of every configured window scheme on RGBD_DETECTIONS
// (the node is DetectorNode, detector_node.hpp).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "rgbd/config.hpp"
#include "rgbd/hog_detector/detector_node.hpp"
#include "rgbd/hog_detector/options.hpp"
#include "rgbd/lcm_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hog-detector: HOG detection on segment images: whitened-hog (learned model, --model) and the "
               "report's prototype matching (ARL-TN-0474 sections 3.3-3.4)"};
  rgbd::NodeOptions node_options;
  node_options.module = "hog-detector";
  rgbd::addNodeOptions(app, node_options);
  rgbd::DetectorOptions detector_options = rgbd::nodeDetectorOptions();
  rgbd::addDetectorOptions(app, detector_options);
  rgbd::DetectorNodeOptions options;
  rgbd::addDetectorNodeOptions(app, options);
  rgbd::enableYamlConfig(app, "hog-detector");
  if (const int parsed = rgbd::parseCommandLine(app, argc, argv); parsed >= 0) return parsed;

  try {
    const std::unique_ptr<rgbd::HogDetector> detector = rgbd::makeDetector(detector_options);
    rgbd::LcmNode node(node_options);
    rgbd::DetectorNode detector_node(node, *detector, options);
    return detector_node.run();
  } catch (const std::exception& e) {
    spdlog::error("hog-detector: {}", e.what());
    return 1;
  }
}
