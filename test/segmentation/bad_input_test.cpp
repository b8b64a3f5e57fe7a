// Bad input never crashes: empty or invalid frames give no segments, bad
// parameters give a clear error at start.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/pcd_frame.hpp"
#include "synthetic_scene.hpp"
#include "test_support.hpp"

namespace {

rgbd::RgbdFrame blankFrame(int w, int h, uint16_t depth_mm) {
  rgbd::RgbdFrame f;
  f.camera.width = w;
  f.camera.height = h;
  f.camera.cx = (w - 1) / 2.0;
  f.camera.cy = (h - 1) / 2.0;
  f.color = cv::Mat(h, w, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth = cv::Mat(h, w, CV_16UC1, cv::Scalar(depth_mm));
  return f;
}

}  // namespace

class BadFrames : public ::testing::TestWithParam<bool> {};

TEST_P(BadFrames, EmptyFrameGivesNoSegments) {
  rgbd::FrameSegmenter seg(rgbd::FrameSegmenterParams::fromConfig("", "", GetParam()));
  rgbd::RgbdFrame f;
  f.camera.width = 0;  // an empty frame carries no grid
  f.camera = rgbd::CameraModel{};
  const rgbd::Segmentation s = seg.compute(f);
  EXPECT_TRUE(s.segments.empty());
}

TEST_P(BadFrames, AllInvalidDepthGivesNoSegments) {
  rgbd::FrameSegmenter seg(rgbd::FrameSegmenterParams::fromConfig("", "", GetParam()));
  const rgbd::Segmentation s = seg.compute(blankFrame(640, 480, 0));
  EXPECT_TRUE(s.segments.empty());
  EXPECT_EQ(cv::countNonZero(rgbd::fullResolutionLabels(s)), 0);
}

TEST_P(BadFrames, TinyFramesGiveNoSegments) {
  rgbd::FrameSegmenter seg(rgbd::FrameSegmenterParams::fromConfig("", "", GetParam()));
  for (auto [w, h] : {std::pair{1, 1}, {2, 1}, {1, 3}, {3, 3}}) {
    const rgbd::Segmentation s = seg.compute(blankFrame(w, h, 1000));
    EXPECT_TRUE(s.segments.empty()) << w << "x" << h;
    EXPECT_EQ(rgbd::fullResolutionLabels(s).size(), cv::Size(w, h));
  }
}

TEST_P(BadFrames, OutOfRangeDepthIsDropped) {
  rgbd::FrameSegmenter seg(rgbd::FrameSegmenterParams::fromConfig("", "", GetParam()));
  EXPECT_TRUE(seg.compute(blankFrame(64, 48, 65535)).segments.empty());  // 65 m: beyond max_depth
  EXPECT_TRUE(seg.compute(blankFrame(64, 48, 100)).segments.empty());    // 0.1 m: nearer than min_depth
}

INSTANTIATE_TEST_SUITE_P(Modes, BadFrames, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "paper" : "fast"; });

TEST(BadInput, MismatchedImagesThrowInvalidArgument) {
  rgbd::FrameSegmenter seg(rgbd::FrameSegmenterParams::fromConfig());
  rgbd::RgbdFrame f = blankFrame(64, 48, 1000);
  f.color = cv::Mat(10, 10, CV_8UC3);
  EXPECT_THROW(seg.compute(f), std::invalid_argument);
}

TEST(BadInput, CloudsWithNaNsAreSegmentedInBothModes) {
  // An organized cloud with NaN holes, and the same cloud handed to the paper path.
  const auto scene = rgbd::synthetic::makeTwoBoxScene(160, 120);
  rgbd::CloudFilterParams fp;
  fp.grid_step = 1;
  rgbd::FilteredCloud cloud = rgbd::CloudFilter(fp).compute(scene.frame);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < cloud.cloud->size(); i += 3) cloud.cloud->points[i].x = nan;
  for (size_t i = 1; i < cloud.cloud->size(); i += 7) cloud.cloud->points[i].normal_x = nan;
  for (bool paper : {false, true}) {
    rgbd::SegmenterParams sp;
    sp.paper_mode = paper;
    sp.min_points = 5;
    sp.distance_threshold = 0.03;
    rgbd::Segmenter seg(sp);
    const rgbd::Segmentation s = seg.compute(cloud);
    for (const auto& segment : s.segments) {
      EXPECT_TRUE(segment.centroid.allFinite());
      EXPECT_GE(segment.bbox.width, 1);
    }
  }
}

TEST(BadInput, UnusableParametersAreRejectedAtStart) {
  {
    rgbd::SegmenterParams p;
    p.distance_threshold = -0.01;
    EXPECT_THROW(rgbd::Segmenter{p}, std::invalid_argument);
    p.distance_threshold = 1e9;
    EXPECT_NE(p.problem().find("distance_threshold"), std::string::npos);
    p = {};
    p.lab_threshold = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(p.problem().find("lab_threshold"), std::string::npos);
    p = {};
    p.min_points = 0;
    EXPECT_FALSE(p.problem().empty());
    p = {};
    p.plane_face_skips = -1;
    EXPECT_NE(p.problem().find("plane_face_skips"), std::string::npos);
  }
  {
    rgbd::CloudFilterParams p;
    p.grid_step = 0;
    EXPECT_THROW(rgbd::CloudFilter{p}, std::invalid_argument);
    p = {};
    p.voxel_leaf = -1;
    EXPECT_NE(p.problem().find("voxel_leaf"), std::string::npos);
    p = {};
    p.max_depth = 0.1;  // below min_depth
    EXPECT_NE(p.problem().find("max_depth"), std::string::npos);
  }
}

TEST(BadInput, BadConfigFilesNameTheFileAndKey) {
  rgbd::test::TempDir dir;
  const std::string unknown = dir.str() + "/unknown.yaml", huge = dir.str() + "/huge.yaml";
  std::ofstream(unknown) << "distance_treshold: 0.01\n";
  std::ofstream(huge) << "lab_threshold: 1e12\n";
  try {
    rgbd::loadSegmenterParams(unknown);
    ADD_FAILURE() << "unknown key accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("treshold"), std::string::npos) << e.what();
  }
  try {
    rgbd::FrameSegmenterParams::fromConfig("", huge);
    ADD_FAILURE() << "huge threshold accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lab_threshold"), std::string::npos) << e.what();
  }
  // The programs say so in one line and exit non-zero.
  const auto r = rgbd::test::runShell(rgbd::test::binDir() + "/rgbd-segment --config " + huge + " --out " +
                                         dir.str() + "/out " + unknown + " 2>&1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("lab_threshold"), std::string::npos) << r.output;
  const auto r2 = rgbd::test::runShell(rgbd::test::binDir() + "/segmenter --lab-threshold -3 2>&1");
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.output.find("lab_threshold"), std::string::npos) << r2.output;
  const auto r3 = rgbd::test::runShell(rgbd::test::binDir() + "/rgbd-segment --out " + dir.str() + "/o " +
                                          dir.str() + "/missing.pcd 2>&1");
  EXPECT_NE(r3.exit_code, 0);
  EXPECT_NE(r3.output.find("missing.pcd"), std::string::npos) << r3.output;
  // A folder given as a cloud (PCL's reader would spin on it for ever) is refused at once.
  try {
    rgbd::loadPcdFrame(dir.str());
    ADD_FAILURE() << "a folder was read as a PCD";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a file"), std::string::npos) << e.what();
  }
}
