// kinect-capture: publishes one rgbd::frame_t per sensor frame (or per frame
// of a recording / dataset) on RGBD_FRAME, with its intrinsics, a sequence
// number and its capture time. The loop (pacing, retries) is CaptureLoop
// (capture_loop.hpp); a live sensor that is lost is retried with the node's
// status DEGRADED; a file source that fails ends the program.

#include <cstdio>

#include "rgbd/capture/capture_loop.hpp"
#include "rgbd/capture/options.hpp"
#include "rgbd/config.hpp"
#include "rgbd/lcm_node.hpp"

using namespace rgbd;
using namespace rgbd::capture;

int main(int argc, char** argv) {
  CLI::App app{"kinect-capture: publishes RGB-D frames (rgbd::frame_t) from a sensor, a recording or a dataset"};
  NodeOptions node_options;
  node_options.module = "kinect-capture";
  addNodeOptions(app, node_options);
  SourceOptions source_options;
  addSourceOptions(app, source_options, "openni2:");
  CaptureOptions options;
  addEncodingOptions(app, options.encoding);
  addCaptureOptions(app, options);
  enableYamlConfig(app, "kinect-capture");
  if (const int code = parseCommandLine(app, argc, argv); code >= 0) return code;

  try {
    finishSourceOptions(app, source_options);
  } catch (const SourceError& e) {
    std::fprintf(stderr, "kinect-capture: %s\n", e.what());
    return 2;
  }
  try {
    LcmNode node(node_options);
    CaptureLoop loop(node, source_options, options);
    const int exit_code = loop.run();
    std::printf("kinect-capture: %s\n", loop.summary().c_str());
    return exit_code;
  } catch (const std::exception& e) {  // the LCM URL or the source cannot be opened
    std::fprintf(stderr, "kinect-capture: %s\n", e.what());
    return 1;
  }
}
