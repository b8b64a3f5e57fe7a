// Table 1 by the labelled object's distance and darkness: what measureLabel reads of a box, and
// how the frame records fall into the bands.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "rgbd/evaluation/bands.hpp"

namespace {

rgbd::RgbdFrame frameWith(cv::Rect box, uint16_t box_mm, cv::Scalar box_rgb) {
  rgbd::RgbdFrame f;
  f.color = cv::Mat(240, 320, CV_8UC3, cv::Scalar(200, 200, 200));
  f.depth = cv::Mat(240, 320, CV_16UC1, cv::Scalar(5000));
  f.color(box).setTo(box_rgb);
  f.depth(box).setTo(box_mm);
  return f;
}

TEST(Bands, TheBoxsMiddleGivesItsDistanceAndLightness) {
  const cv::Rect box(100, 60, 80, 120);
  // The border of the box is background (5 m, light): only its middle half counts.
  rgbd::RgbdFrame f = frameWith(cv::Rect(110, 75, 60, 90), 2400, cv::Scalar(20, 20, 20));
  const rgbd::LabelAppearance a = rgbd::measureLabel(f, box);
  EXPECT_NEAR(a.distance_m, 2.4, 1e-9);
  EXPECT_LT(a.lightness, 10);  // near black (L* of 20/255 grey is ~6)
  // Missing depth is left out of the median; none at all: -1.
  f.depth(cv::Rect(120, 90, 40, 60)).setTo(0);
  EXPECT_DOUBLE_EQ(rgbd::measureLabel(f, box).distance_m, -1);
  EXPECT_DOUBLE_EQ(rgbd::measureLabel(f, cv::Rect(400, 400, 10, 10)).distance_m, -1);
}

TEST(Bands, FramesFallIntoTheirBandsAndDarkCountsToo) {
  rgbd::Table1 t;
  t.methods = {"m"};
  rgbd::FrameAppearances app;
  const double dist[] = {1.0, 2.5, 3.5, 4.0, -1};
  const double light[] = {60, 15, 80, 10, 50};
  const bool found[] = {true, true, false, true, false};
  for (int i = 0; i < 5; ++i) {
    rgbd::FrameRecord r;
    r.sequence = "s";
    r.frame = i;
    r.method = "m";
    r.outcome = found[i] ? rgbd::FrameOutcome::kFound : rgbd::FrameOutcome::kMissed;
    t.records.push_back(r);
    app[{"s", i}] = {dist[i], light[i]};
  }
  rgbd::FrameRecord bare;  // a frame without a label has no appearance: not in any band
  bare.sequence = "s";
  bare.frame = 9;
  bare.method = "m";
  bare.outcome = rgbd::FrameOutcome::kFalsePositive;
  t.records.push_back(bare);
  const rgbd::BandEdges e;
  const auto b = rgbd::bandTable(t, app, e);
  const auto names = rgbd::bandNames(e);
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names[4], "dark (L* < 20)");
  EXPECT_EQ(b.at("m").at("< 2 m").labelled, 1);
  EXPECT_EQ(b.at("m").at("2-3 m").found, 1);
  EXPECT_EQ(b.at("m").at("> 3 m").labelled, 2);
  EXPECT_EQ(b.at("m").at("> 3 m").found, 1);
  EXPECT_EQ(b.at("m").at("no depth").labelled, 1);
  EXPECT_EQ(b.at("m").at(names[4]).labelled, 2);  // L* 15 and 10
  EXPECT_EQ(b.at("m").at(names[4]).found, 2);
  const nlohmann::json j = rgbd::bandJson(b, t.methods, e);
  EXPECT_DOUBLE_EQ(j["methods"]["m"]["> 3 m"]["fraction"].get<double>(), 0.5);
  EXPECT_NE(rgbd::bandMarkdown(b, t.methods, e).find("| m | 1.00 (1 / 1) | 1.00 (1 / 1) | 0.50 (1 / 2) |"),
            std::string::npos)
      << rgbd::bandMarkdown(b, t.methods, e);
}

}  // namespace
