// cloud-filter: RGBD_FRAME (rgbd::frame_t) -> RGBD_CLOUD (rgbd::point_cloud_t).

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "rgbd/cloud_codec.hpp"
#include "rgbd/cloud_filter/cloud_filter.hpp"
#include "rgbd/config.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/point_cloud_t.hpp"
#include "rgbd/stage_runner.hpp"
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
  rgbd::CloudEncoding encoding = rgbd::CloudEncoding::kGrid;
  const std::map<std::string, rgbd::CloudEncoding> encodings = {{"grid", rgbd::CloudEncoding::kGrid},
                                                                {"float", rgbd::CloudEncoding::kFloat}};
  app.add_option("--cloud-encoding", encoding,
                 "grid: organized clouds as z + colour + int16 normals (14 B a point, x and y recomputed exactly); "
                 "float: x, y, z and normals as floats (28 B a point)")
      ->transform(CLI::CheckedTransformer(encodings, CLI::ignore_case))
      ->default_str("grid");
  bool latest_only = true;
  app.add_option("--latest-only", latest_only,
                 "Filter on a thread of its own, always the newest frame, while frames keep arriving (false: in the "
                 "LCM handler, where LCM's full queue drops the newest frames, so a filter slower than the frame rate "
                 "works on old ones)")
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
    // Kept from frame to frame so their memory is reused (used by one thread at a time).
    rgbd::FilteredCloud cloud;
    rgbd::point_cloud_t out;
    auto work = [&](const rgbd::frame_t& msg) {
      try {
        const rgbd::RgbdFrame frame = rgbd::decodeFrame(msg);
        filter.compute(frame, cloud);
        rgbd::toMessage(cloud, out, encoding);
      } catch (const std::exception& e) {
        throw std::runtime_error(std::string("frame ") + std::to_string(msg.seq) + ": " + e.what());
      }
      return out;
    };
    return rgbd::runStage<rgbd::frame_t, rgbd::point_cloud_t>(
        node, {in_channel, out_channel, queue, latest_only}, work);
  } catch (const std::exception& e) {
    std::cerr << "cloud-filter: " << e.what() << "\n";
    return 1;
  }
}
