// segmenter: RGBD_CLOUD (rgbd::point_cloud_t) -> RGBD_SEGMENTS (rgbd::segment_list_t).

#include <CLI/CLI.hpp>
#include <iostream>

#include "rgbd/cloud_codec.hpp"
#include "rgbd/config.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/point_cloud_t.hpp"
#include "rgbd/segment_list_t.hpp"
#include "rgbd/segmenter/segmenter.hpp"
#include "rgbd/stage_runner.hpp"

int main(int argc, char** argv) {
  CLI::App app("segmenter: segments filtered point clouds into object hypotheses (report 3.2)");
  rgbd::NodeOptions node_options;
  node_options.module = "segmenter";
  rgbd::SegmenterParams params;
  std::string in_channel = rgbd::kCloudChannel, out_channel = rgbd::kSegmentsChannel;
  int queue = 1, label_zlib = 1;
  rgbd::addNodeOptions(app, node_options);
  app.add_option("--input-channel", in_channel, "channel of rgbd::point_cloud_t")->capture_default_str();
  app.add_option("--output-channel", out_channel, "channel of rgbd::segment_list_t")->capture_default_str();
  app.add_option("--queue", queue, "clouds queued before old ones are dropped (1-2 for frame streams)")
      ->check(CLI::Range(1, 30))
      ->capture_default_str();
  app.add_option("--label-zlib", label_zlib, "zlib level of the label image (-1 = raw)")
      ->check(CLI::Range(-1, 9))
      ->capture_default_str();
  bool latest_only = true;
  app.add_option("--latest-only", latest_only,
                 "Segment on a thread of its own, always the newest cloud, while clouds keep arriving (false: in the "
                 "LCM handler, where LCM's full queue drops the newest clouds, so a segmenter slower than the frame "
                 "rate works on old ones)")
      ->capture_default_str();
  rgbd::addSegmenterOptions(app, params);
  rgbd::enableYamlConfig(app, "segmenter");
  if (const int code = rgbd::parseCommandLine(app, argc, argv); code >= 0) return code;
  if (const std::string why = params.problem(); !why.empty()) {
    std::cerr << "segmenter: " << why << "\n";
    return 2;
  }
  try {
    rgbd::Segmenter segmenter(params);
    rgbd::LcmNode node(node_options);
    rgbd::FilteredCloud cloud;  // kept from frame to frame so its memory is reused (one thread at a time)
    auto work = [&](const rgbd::point_cloud_t& msg) {
      try {
        rgbd::fromMessage(msg, cloud);
        rgbd::Segmentation s = segmenter.compute(cloud);
        s.utime = msg.utime;
        s.seq = msg.seq;
        return rgbd::toMessage(s, label_zlib);
      } catch (const std::exception& e) {
        throw std::runtime_error(std::string("cloud ") + std::to_string(msg.seq) + ": " + e.what());
      }
    };
    return rgbd::runStage<rgbd::point_cloud_t, rgbd::segment_list_t>(
        node, {in_channel, out_channel, queue, latest_only}, work);
  } catch (const std::exception& e) {
    std::cerr << "segmenter: " << e.what() << "\n";
    return 1;
  }
}
