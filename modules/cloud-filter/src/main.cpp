// cloud-filter: RGBD_FRAME (rgbd::frame_t) -> RGBD_CLOUD (rgbd::point_cloud_t).
#include <CLI/CLI.hpp>
#include <iostream>

#include "rgbd/cloud_filter/cloud_filter.hpp"
#include "rgbd/cloud_filter/point_cloud_conversion.hpp"
#include "rgbd/config.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/point_cloud_t.hpp"
#include "rgbd/status_t.hpp"

int main(int argc, char** argv) {
  CLI::App app("cloud-filter: filters RGB-D frames into point clouds with colours and normals (report 3.1)");
  rgbd::NodeOptions node_options;
  node_options.module = "cloud-filter";
  rgbd::CloudFilterParams params;
  std::string in_channel = rgbd::kFrameChannel, out_channel = rgbd::kCloudChannel;
  int queue = 1;
  rgbd::addNodeOptions(app, node_options);
  app.add_option("--input-channel", in_channel, "channel of rgbd::frame_t")->capture_default_str();
  app.add_option("--output-channel", out_channel, "channel of rgbd::point_cloud_t")->capture_default_str();
  app.add_option("--queue", queue, "frames queued before old ones are dropped (1-2 for frame streams)")
      ->check(CLI::Range(1, 30))
      ->capture_default_str();
  rgbd::addCloudFilterOptions(app, params);
  rgbd::enableYamlConfig(app, "cloud-filter");
  if (const int code = rgbd::parseCommandLine(app, argc, argv); code >= 0) return code;
  if (const std::string why = params.problem(); !why.empty()) {
    std::cerr << "cloud-filter: " << why << "\n";
    return 2;
  }
  try {
    rgbd::CloudFilter filter(params);
    rgbd::LcmNode node(node_options);
    node.subscribe<rgbd::frame_t>(
        in_channel,
        [&](const rgbd::frame_t& msg) {
          try {
            const rgbd::RgbdFrame frame = rgbd::decodeFrame(msg);
            node.publish(out_channel, rgbd::toMessage(filter.compute(frame)));
          } catch (const std::exception& e) {
            node.reportError(std::string("frame ") + std::to_string(msg.seq) + ": " + e.what());
          }
        },
        queue);
    return node.run();
  } catch (const std::exception& e) {
    std::cerr << "cloud-filter: " << e.what() << "\n";
    return 1;
  }
}
