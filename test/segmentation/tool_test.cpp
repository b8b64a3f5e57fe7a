// rgbd-segment's inputs end to end: a sequence folder, a folder of PCDs and an LCM log of
// rgbd::frame_t give one 16-bit label PNG (and overlay) per frame, named after the frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "rgbd/frame_t.hpp"
#include "rgbd/segmenter/segmentation_eval.hpp"
#include "rgbd/sequence_folder.hpp"
#include "synthetic_scene.hpp"
#include "test_log.hpp"
#include "test_support.hpp"

namespace {

cv::Mat boxTruth(const rgbd::synthetic::SyntheticScene& scene) {
  cv::Mat gt = scene.truth.clone();
  gt.setTo(20, scene.truth == 2);
  gt.setTo(30, scene.truth == 3);
  return gt;
}

void expectBoxesIn(const std::string& png, const rgbd::synthetic::SyntheticScene& scene) {
  const cv::Mat labels = cv::imread(png, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(labels.empty()) << png;
  EXPECT_EQ(labels.type(), CV_16UC1);
  EXPECT_EQ(labels.size(), cv::Size(640, 480));
  const rgbd::SegmentationScore s = rgbd::scoreSegmentation(labels, boxTruth(scene));
  EXPECT_EQ(s.recalled, 2) << png;
}

}  // namespace

TEST(RgbdSegment, SequenceFolderGivesOnePngPerFrameNamedByTimestamp) {
  rgbd::test::TempDir dir;
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  {
    rgbd::SequenceWriter writer(dir.str() + "/seq", scene.frame.camera);
    writer.write(scene.frame, 100.5);
    writer.write(scene.frame, 100.6);
  }
  const auto r = rgbd::test::runShell(rgbd::test::binDir() + "/rgbd-segment --out " + dir.str() + "/out " + dir.str() +
                                      "/seq 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"100.500000", "100.600000"}) {
    expectBoxesIn(dir.str() + "/out/" + name + ".png", scene);
    EXPECT_TRUE(std::filesystem::exists(dir.str() + "/out/" + name + "_overlay.png"));
  }
}

// Two sequences with the same timestamps (the generated presets) in one --out: each in a folder of
// its own name, none overwritten.
TEST(RgbdSegment, SeveralInputsWriteIntoAFolderEach) {
  rgbd::test::TempDir dir;
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  for (const char* seq : {"/a/seq", "/b/seq", "/c"}) {
    rgbd::SequenceWriter writer(dir.str() + seq, scene.frame.camera);
    writer.write(scene.frame, 100.5);
  }
  const auto r = rgbd::test::runShell(rgbd::test::binDir() + "/rgbd-segment --no-overlay --out " + dir.str() + "/out " +
                                      dir.str() + "/a/seq " + dir.str() + "/b/seq/ " + dir.str() + "/c 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"seq", "seq-2", "c"}) expectBoxesIn(dir.str() + "/out/" + name + "/100.500000.png", scene);
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/out/100.500000.png"));
  const auto missing = rgbd::test::runShell(rgbd::test::binDir() + "/rgbd-segment --out " + dir.str() + "/out2 " +
                                            dir.str() + "/c " + dir.str() + "/nothing 2>&1");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find(dir.str() + "/nothing: no such file or folder"), std::string::npos) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/out2/c")) << "nothing written before the inputs were checked";
}

// A folder of PCDs that is not a sequence folder (mOSD's layout): one PNG per PCD, named after it.
TEST(RgbdSegment, FolderOfPcdFilesGivesOnePngPerFile) {
  rgbd::test::TempDir dir;
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  const auto& cam = scene.frame.camera;
  pcl::PointCloud<pcl::PointXYZRGB> cloud(cam.width, cam.height);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      pcl::PointXYZRGB& p = cloud.at(u, v);
      const uint16_t mm = scene.frame.depth.at<uint16_t>(v, u);
      const Eigen::Vector3f xyz = mm ? cam.backProject(u, v, mm * 0.001f)
                                     : Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
      p.x = xyz.x(), p.y = xyz.y(), p.z = xyz.z();
      const cv::Vec3b c = scene.frame.color.at<cv::Vec3b>(v, u);
      p.r = c[0], p.g = c[1], p.b = c[2];
    }
  cloud.is_dense = false;
  std::filesystem::create_directories(dir.str() + "/clouds");
  for (const char* name : {"a", "b"})
    ASSERT_EQ(pcl::io::savePCDFileBinary(dir.str() + "/clouds/" + name + ".pcd", cloud), 0);
  const auto r = rgbd::test::runShell(rgbd::test::binDir() + "/rgbd-segment --no-overlay --out " + dir.str() + "/out " +
                                      dir.str() + "/clouds 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expectBoxesIn(dir.str() + "/out/a.png", scene);
  expectBoxesIn(dir.str() + "/out/b.png", scene);
}

TEST(RgbdSegment, LcmLogOfFramesGivesOnePngPerFrame) {
  rgbd::test::TempDir dir;
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  const std::string log_path = dir.str() + "/frames.lcmlog";
  {
    lcm::LogFile log(log_path, "w");
    ASSERT_TRUE(log.good());
    for (int i = 0; i < 2; ++i) {
      rgbd::RgbdFrame f = scene.frame;
      f.seq = i;
      f.utime = 1000000 + i;
      ASSERT_TRUE(rgbd::test::appendToLog(log, "RGBD_FRAME", rgbd::encodeFrame(f, rgbd::FrameEncoding{}), f.utime, i));
    }
  }
  const auto r = rgbd::test::runShell(rgbd::test::binDir() + "/rgbd-segment --mode fast --out " + dir.str() + "/out " +
                                      log_path + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expectBoxesIn(dir.str() + "/out/1000000.png", scene);
  expectBoxesIn(dir.str() + "/out/1000001.png", scene);
}
