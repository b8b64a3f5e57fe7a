// rgbd-viewer's node over LCM's in-process memq:// provider: a frame, its
// segments and its detections published on their channels become one PNG.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/segment_list_t.hpp"
#include "rgbd/viewer/viewer_node.hpp"
#include "rgbd/sequence_folder.hpp"
#include "scene.hpp"
#include "test_support.hpp"

using namespace rgbd;
using namespace rgbd::viewer;
using namespace rgbd::viewer::test;

namespace {

NodeOptions memq() {
  NodeOptions o;
  o.module = "rgbd-viewer";
  o.lcm_url = "memq://";
  o.status_period_s = 3600;
  return o;
}

// `undecodable`: the depth is labelled zstd but is no Zstandard frame (it passes validation).
void publishAll(LcmNode& node, int64_t seq, bool segments = true, bool detections = true, bool undecodable = false) {
  const RgbdFrame f = makeFrame(seq);
  FrameEncoding enc;
  enc.color = ColorEncoding::kRaw;  // exact pixels through the codec
  frame_t fm = encodeFrame(f, enc);
  if (undecodable) {
    fm.depth_encoding = frame_t::DEPTH_U16_MM_ZSTD;
    fm.depth_data.assign(16, 0xAB);
    fm.depth_size = 16;
  }
  node.lcm().publish(kFrameChannel, &fm);
  if (segments) {
    const segment_list_t sm = toMessage(makeSegmentation(f));
    node.lcm().publish(kSegmentsChannel, &sm);
  }
  if (detections) {
    const detection_list_t dm = toMessage(makeDetections(f, f.camera.backProject(235, 100, 1.9)));
    node.lcm().publish(kDetectionsChannel, &dm);
  }
}

void spin(LcmNode& node) {
  for (int i = 0; i < 20; ++i) node.spinOnce(0);
}

}  // namespace

TEST(ViewerNode, WritesThePanelOfAJoinedFrame) {
  rgbd::test::TempDir dir;
  LcmNode node(memq());
  ViewerNodeOptions o;
  o.out_dir = (dir.path() / "out").string();  // created by the node
  ViewerNode viewer(node, o);
  publishAll(node, 42);
  spin(node);
  EXPECT_EQ(viewer.rendered(), 1);
  const std::string path = (dir.path() / "out" / "frame_000042.png").string();
  EXPECT_EQ(viewer.lastWritten(), path);
  const cv::Mat png = cv::imread(path, cv::IMREAD_COLOR);  // BGR
  ASSERT_FALSE(png.empty()) << path;
  ASSERT_EQ(png.cols, 3 * kWidth);
  const int top = png.rows - kHeight;
  const cv::Vec3b c3 = segmentColor(3);
  EXPECT_EQ(png.at<cv::Vec3b>(top + 100, kBoxA.x), cv::Vec3b(c3[2], c3[1], c3[0]));        // overlay
  EXPECT_EQ(png.at<cv::Vec3b>(top + 100, kWidth + 70), cv::Vec3b(c3[2], c3[1], c3[0]));    // labels
  int red = 0;  // the sphere in the 3-D view
  for (int y = top; y < png.rows; ++y)
    for (int x = 2 * kWidth; x < png.cols; ++x) red += png.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 0, 255);
  EXPECT_GT(red, 0);
  EXPECT_EQ(node.counters().dropped, 0);
  EXPECT_EQ(node.counters().rejected, 0);
}

TEST(ViewerNode, CountsUnjoinableFramesAsDroppedAndRendersEveryNth) {
  rgbd::test::TempDir dir;
  LcmNode node(memq());
  ViewerNodeOptions o;
  o.out_dir = dir.str();
  o.every = 2;
  o.panels = {"overlay"};
  ViewerNode viewer(node, o);
  publishAll(node, 1, true, false);  // its detections never come
  publishAll(node, 2);
  publishAll(node, 3);
  publishAll(node, 4);
  spin(node);
  EXPECT_EQ(viewer.joined(), 3);
  EXPECT_EQ(viewer.rendered(), 2);
  EXPECT_FALSE(std::filesystem::exists(viewer.pngPath(1)));
  EXPECT_TRUE(std::filesystem::exists(viewer.pngPath(2)));
  EXPECT_FALSE(std::filesystem::exists(viewer.pngPath(3)));
  EXPECT_TRUE(std::filesystem::exists(viewer.pngPath(4)));
  EXPECT_EQ(node.counters().dropped, 1);
  EXPECT_EQ(cv::imread(viewer.pngPath(2)).cols, kWidth);
}

// Frames are decoded only when rendered: an undecodable frame that --every skips costs
// nothing and is not looked at; one that would be rendered is rejected, not drawn.
TEST(ViewerNode, DecodesOnlyTheFramesItRenders) {
  rgbd::test::TempDir dir;
  LcmNode node(memq());
  ViewerNodeOptions o;
  o.out_dir = dir.str();
  o.every = 2;
  o.panels = {"overlay"};
  ViewerNode viewer(node, o);
  publishAll(node, 1);
  publishAll(node, 2, true, true, true);  // skipped by --every: never decoded
  publishAll(node, 3, true, true, true);  // to be rendered: fails to decode
  publishAll(node, 4);
  spin(node);
  EXPECT_EQ(viewer.joined(), 4);
  EXPECT_EQ(viewer.rendered(), 1);
  EXPECT_TRUE(std::filesystem::exists(viewer.pngPath(1)));
  EXPECT_FALSE(std::filesystem::exists(viewer.pngPath(3)));
  EXPECT_EQ(node.counters().rejected, 1);
  EXPECT_NE(node.counters().last_error.find("frame 3"), std::string::npos) << node.counters().last_error;
}

TEST(ViewerNode, MalformedMessagesAreRejectedNotRendered) {
  rgbd::test::TempDir dir;
  LcmNode node(memq());
  ViewerNodeOptions o;
  o.out_dir = dir.str();
  ViewerNode viewer(node, o);
  const uint8_t junk[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  node.lcm().publish(kSegmentsChannel, junk, sizeof(junk));
  node.lcm().publish(kDetectionsChannel, junk, sizeof(junk));
  spin(node);
  EXPECT_EQ(node.counters().rejected, 2);
  EXPECT_EQ(viewer.rendered(), 0);
}

TEST(ViewerNode, FramesOnlyWhenTheOtherChannelsAreOff) {
  rgbd::test::TempDir dir;
  LcmNode node(memq());
  ViewerNodeOptions o;
  o.out_dir = dir.str();
  o.segments_channel = "";
  o.detections_channel = "";
  ViewerNode viewer(node, o);
  publishAll(node, 7, false, false);
  spin(node);
  EXPECT_TRUE(std::filesystem::exists(viewer.pngPath(7)));
}

TEST(ViewerNode, ProgramHelpAndDisplayWithoutX) {
  const std::string bin = rgbd::test::binDir() + "/rgbd-viewer";
  const auto help = rgbd::test::runShell(bin + " --help");
  EXPECT_EQ(help.exit_code, 0) << help.output;
  EXPECT_NE(help.output.find("--view-yaw"), std::string::npos);
  const auto display = rgbd::test::runShell("env -u DISPLAY " + bin + " --display --lcm-url memq://");
  EXPECT_EQ(display.exit_code, 2) << display.output;
  EXPECT_NE(display.output.find("DISPLAY is not set"), std::string::npos) << display.output;
  EXPECT_EQ(std::count(display.output.begin(), display.output.end(), '\n'), 1) << display.output;
  const auto bad = rgbd::test::runShell(bin + " --panels nosuch --lcm-url memq://");
  EXPECT_NE(bad.exit_code, 0);
}

TEST(ViewerNode, DrawsGroundTruthOfTheSequenceFolder) {
  rgbd::test::TempDir dir;
  const RgbdFrame f = makeFrame(3);  // utime 1000003 us
  const cv::Rect truth_box(10, 170, 40, 40);
  {
    SequenceWriter writer((dir.path() / "seq").string(), f.camera);
    writer.write(f, 1.000003, {{truth_box, "backpack"}});
  }
  LcmNode node(memq());
  ViewerNodeOptions o;
  o.out_dir = (dir.path() / "out").string();
  o.truth_folder = (dir.path() / "seq").string();
  o.panels = {"overlay"};
  o.panel.caption = false;
  ViewerNode viewer(node, o);
  publishAll(node, 3);
  spin(node);
  const cv::Mat png = cv::imread(viewer.pngPath(3));
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.at<cv::Vec3b>(172, truth_box.x), cv::Vec3b(0, 255, 0));  // dashed green, BGR
  // No labels.csv is a clear error.
  o.truth_folder = dir.str() + "/nosuch";
  EXPECT_THROW(ViewerNode(node, o), std::runtime_error);
}
