#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "rgbd/sequence_folder.hpp"
#include "test_messages.hpp"
#include "test_support.hpp"

using namespace rgbd;

TEST(SequenceFolder, WriteThenReadRoundTrip) {
  test::TempDir dir;
  const std::string path = dir.str() + "/seq01";
  CameraModel cam;
  cam.width = 64;
  cam.height = 48;
  {
    SequenceWriter w(path, cam, 5000.0);
    for (int i = 0; i < 3; ++i) {
      RgbdFrame f = test::makeRgbdFrame(64, 48, i);
      w.write(f, 100.0 + i / 30.0, i == 1 ? std::vector<BoxLabel>{{cv::Rect(5, 6, 10, 12), "backpack"}} : std::vector<BoxLabel>{});
    }
  }
  const SequenceFolder seq = SequenceFolder::open(path);
  EXPECT_EQ(seq.name(), "seq01");
  ASSERT_EQ(seq.size(), 3u);
  EXPECT_TRUE(seq.hasLabels());
  EXPECT_EQ(seq.camera().width, 64);
  EXPECT_DOUBLE_EQ(seq.depthScale(), 5000.0);
  EXPECT_NEAR(seq.timestamp(2), 100.0 + 2 / 30.0, 1e-6);
  ASSERT_EQ(seq.labels(1).size(), 1u);
  EXPECT_EQ(seq.labels(1)[0].box, cv::Rect(5, 6, 10, 12));
  EXPECT_EQ(seq.labels(1)[0].label, "backpack");
  EXPECT_TRUE(seq.labels(0).empty());
  const RgbdFrame back = seq.load(2);
  const RgbdFrame orig = test::makeRgbdFrame(64, 48, 2);
  EXPECT_EQ(cv::norm(back.color, orig.color, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(back.depth, orig.depth, cv::NORM_INF), 0.0);  // mm * 5 fits 16 bits exactly
  EXPECT_EQ(back.seq, 2);
}

TEST(SequenceFolder, ErrorsNameTheProblem) {
  test::TempDir dir;
  auto message = [](const std::string& path) {
    try {
      SequenceFolder::open(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(opened)");
  };
  EXPECT_NE(message(dir.str() + "/absent").find("not a folder"), std::string::npos);
  const std::string path = dir.str() + "/seq";
  {
    SequenceWriter w(path, CameraModel{525, 525, 31.5, 23.5, 64, 48}, 5000.0);
    w.write(test::makeRgbdFrame(64, 48), 1.0);
  }
  std::ofstream(path + "/rgb.txt", std::ios::app) << "2.000000 rgb/2.000000.png\n";
  EXPECT_NE(message(path).find("rgb/2.000000.png does not exist"), std::string::npos) << message(path);
  std::filesystem::remove(path + "/camera.yaml");
  EXPECT_NE(message(path).find("camera.yaml"), std::string::npos);
}

TEST(SequenceFolder, DepthOfAnotherSizeThanColourIsAnError) {
  test::TempDir dir;
  const std::string path = dir.str() + "/seq";
  {
    SequenceWriter w(path, CameraModel{525, 525, 31.5, 23.5, 64, 48}, 5000.0);
    w.write(test::makeRgbdFrame(64, 48), 1.0);
  }
  cv::imwrite(path + "/depth/1.000000.png", cv::Mat::zeros(10, 10, CV_16UC1));
  const SequenceFolder seq = SequenceFolder::open(path);
  try {
    seq.load(0);
    FAIL() << "loaded a 10x10 depth with a 64x48 colour";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("10x10"), std::string::npos) << e.what();
  }
}
