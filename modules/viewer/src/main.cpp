// rgbd-viewer: RGBD_FRAME + RGBD_SEGMENTS + RGBD_DETECTIONS -> one panel per frame
// (colour with boxes | false-colour labels | 3-D view of the segmented cloud), as PNGs or in a window.
#include <CLI/CLI.hpp>
#include <iostream>

#include "rgbd/config.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/viewer/viewer_node.hpp"

int main(int argc, char** argv) {
  CLI::App app(
      "rgbd-viewer: joins frames, segments and detections by seq and utime and renders each as a panel: the colour image "
      "with segment and detection boxes, the segment labels, and the segmented cloud from a virtual viewpoint "
      "with the best detection as a red sphere (report Figures 1 and 3). Writes PNGs (headless) or shows a window.");
  rgbd::NodeOptions node_options;
  node_options.module = "rgbd-viewer";
  rgbd::viewer::ViewerNodeOptions options;
  rgbd::addNodeOptions(app, node_options);
  rgbd::viewer::addViewerOptions(app, options);
  rgbd::enableYamlConfig(app, "viewer");
  if (const int code = rgbd::parseCommandLine(app, argc, argv); code >= 0) return code;
  if (const std::string why = rgbd::viewer::problem(options); !why.empty()) {
    std::cerr << "rgbd-viewer: " << why << "\n";
    return 2;
  }
  try {
    rgbd::LcmNode node(node_options);
    rgbd::viewer::ViewerNode viewer(node, options);
    return viewer.run();
  } catch (const std::exception& e) {
    std::cerr << "rgbd-viewer: " << e.what() << "\n";
    return 1;
  }
}
