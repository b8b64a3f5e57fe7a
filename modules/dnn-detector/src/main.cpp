// dnn-detector: RGBD_FRAME + RGBD_SEGMENTS -> RGBD_EVIDENCE: a COCO-trained network's evidence
// per segment (class scores and an embedding), which hog-detector's model weighs beside HOG.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>

#include "rgbd/config.hpp"
#include "rgbd/dnn_detector/dnn_node.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/status_t.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dnn-detector: a COCO-trained network (YOLOX-Nano, OpenCV dnn, CPU) on each candidate segment's "
               "crop, enlarged to the network's input; publishes class scores and an embedding per segment"};
  rgbd::NodeOptions node_options;
  node_options.module = "dnn-detector";
  rgbd::addNodeOptions(app, node_options);
  rgbd::dnn::EvidenceParams params;
  rgbd::addEvidenceOptions(app, params);
  rgbd::DnnNodeOptions options;
  rgbd::addDnnNodeOptions(app, options);
  rgbd::enableYamlConfig(app, "dnn-detector");
  if (const int parsed = rgbd::parseCommandLine(app, argc, argv); parsed >= 0) return parsed;
  try {
    if (const std::string why = rgbd::dnn::checkEvidenceParams(params); !why.empty())
      throw std::invalid_argument(why);
    // The build's network absent (a machine without ../shared/models, or an install without it):
    // the pipeline runs on without the network's evidence, and says so. A network given that
    // does not load stops the program.
    if (params.network.empty() && !std::filesystem::exists(rgbd::dnn::defaultNetworkPath())) {
      rgbd::LcmNode node(node_options);
      node.setState(rgbd::status_t::STATE_DEGRADED);
      node.reportError("no network at " + rgbd::dnn::defaultNetworkPath() +
                       " (give --network FILE): the network's evidence is off");
      return node.run();
    }
    rgbd::dnn::EvidenceExtractor extractor(params);  // a network that does not load stops here, naming the file
    rgbd::LcmNode node(node_options);
    rgbd::DnnNode dnn_node(node, extractor, options);
    return dnn_node.run();
  } catch (const std::exception& e) {
    spdlog::error("dnn-detector: {}", e.what());
    return 1;
  }
}
