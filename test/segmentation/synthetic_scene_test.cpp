// Segments of a ray-cast frame whose answer is known: two boxes on a table.
#include <gtest/gtest.h>

#include <map>

#include <cstdlib>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/drawing.hpp"
#include "rgbd/segmenter/segmentation_eval.hpp"
#include "synthetic_scene.hpp"

namespace {

struct Truth {
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  cv::Rect bbox;
  int pixels = 0;
};

// The visible surface of object `id` in the ground truth: centroid of its back-projected pixels and its box.
Truth truthOf(const rgbd::synthetic::SyntheticScene& s, int id) {
  Truth t;
  int u0 = 1 << 30, v0 = 1 << 30, u1 = -1, v1 = -1;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v = 0; v < s.truth.rows; ++v)
    for (int u = 0; u < s.truth.cols; ++u) {
      if (s.truth.at<uint16_t>(v, u) != id) continue;
      sum += s.frame.camera.backProject(u, v, s.frame.depth.at<uint16_t>(v, u) * 0.001).cast<double>();
      ++t.pixels;
      u0 = std::min(u0, u), v0 = std::min(v0, v), u1 = std::max(u1, u), v1 = std::max(v1, v);
    }
  t.centroid = (sum / t.pixels).cast<float>();
  t.bbox = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  return t;
}

void expectTwoBoxes(const rgbd::synthetic::SyntheticScene& scene, const rgbd::Segmentation& seg, int bbox_tolerance,
                    float centroid_tolerance, double min_iou, bool expect_support) {
  // Ground truth with the boxes as scored segments (2, 3 -> 20, 30), the plane unscored.
  cv::Mat gt = scene.truth.clone();
  gt.setTo(20, scene.truth == 2);
  gt.setTo(30, scene.truth == 3);
  const cv::Mat labels = rgbd::fullResolutionLabels(seg, scene.frame.depth);
  if (const char* dump = std::getenv("RGBD_DUMP_OVERLAY"))  // to look at a failure
    cv::imwrite(std::string(dump) + (seg.paper_mode ? "_paper.png" : "_fast.png"), rgbd::overlayLabelsBgr(scene.frame.color, labels));
  if (std::getenv("RGBD_DUMP_OVERLAY"))
    for (const auto& x : seg.segments)
      std::cerr << "segment " << x.id << " n=" << x.num_points << " bbox=" << x.bbox << " c=" << x.centroid.transpose() << "\n";
  const rgbd::SegmentationScore score = rgbd::scoreSegmentation(labels, gt);
  EXPECT_EQ(score.gt_segments, 2);
  EXPECT_EQ(score.recalled, 2);
  EXPECT_GE(score.weightedOverlap(), min_iou);
  EXPECT_EQ(score.over_segmented, 0);
  EXPECT_EQ(score.under_segmented, 0);
  for (int k = 0; k < 2; ++k) {
    const Truth t = truthOf(scene, 2 + k);
    // The segment holding most of box k's pixels.
    std::map<int, int> votes;
    for (int v = 0; v < gt.rows; ++v)
      for (int u = 0; u < gt.cols; ++u)
        if (scene.truth.at<uint16_t>(v, u) == 2 + k && labels.at<uint16_t>(v, u)) ++votes[labels.at<uint16_t>(v, u)];
    ASSERT_FALSE(votes.empty()) << "box " << k << " not segmented";
    const int id = std::max_element(votes.begin(), votes.end(), [](auto a, auto b) { return a.second < b.second; })->first;
    const auto it = std::find_if(seg.segments.begin(), seg.segments.end(), [&](const auto& s) { return s.id == id; });
    ASSERT_NE(it, seg.segments.end());
    SCOPED_TRACE("box " + std::to_string(k));
    EXPECT_LT((it->centroid - t.centroid).norm(), centroid_tolerance);
    EXPECT_NEAR(it->bbox.x, t.bbox.x, bbox_tolerance);
    EXPECT_NEAR(it->bbox.y, t.bbox.y, bbox_tolerance);
    EXPECT_NEAR(it->bbox.br().x, t.bbox.br().x, bbox_tolerance);
    EXPECT_NEAR(it->bbox.br().y, t.bbox.br().y, bbox_tolerance);
    EXPECT_GT(it->radius, 0.05f);
    EXPECT_LT(it->radius, 0.3f);
    EXPECT_GE(it->extent[0], it->extent[1]);
    EXPECT_GE(it->extent[1], it->extent[2]);
    if (expect_support) {
      EXPECT_NEAR(it->support_height, 0.40f - t.centroid.y(), 0.01f);  // table at y = 0.4 m
    }
    // Box 0 is red, box 1 blue: a* of red is strongly positive, b* of blue strongly negative.
    if (k == 0) {
      EXPECT_GT(it->mean_lab[1], 40.0f);
    }
    if (k == 1) {
      EXPECT_LT(it->mean_lab[2], -40.0f);
    }
  }
}

}  // namespace

TEST(SyntheticScene, FastModeFindsExactlyTheTwoBoxes) {
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  rgbd::FrameSegmenter segmenter(rgbd::FrameSegmenterParams::fromConfig());
  const rgbd::Segmentation seg = segmenter.compute(scene.frame);
  EXPECT_EQ(seg.segments.size(), 2u) << "the table plane must be removed and nothing else found";
  ASSERT_FALSE(segmenter.segmenter().planes().empty());
  const rgbd::Plane& table = segmenter.segmenter().planes().front();
  EXPECT_NEAR(table.normal.y(), -1.0f, 0.01f);  // toward the camera (up, in the optical frame)
  EXPECT_NEAR(table.d, 0.40f, 0.01f);
  EXPECT_EQ(seg.label_step, 2);
  EXPECT_EQ(seg.labels.cols, 320);
  // The bottom grid rows of a box get normals blended with the table (the
  // tangent spans the concave crease) and are lost: up to 3 grid rows = 6 px.
  expectTwoBoxes(scene, seg, 6, 0.01f, 0.85, true);
}

TEST(SyntheticScene, FastModeAtFullResolution) {
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  auto params = rgbd::FrameSegmenterParams::fromConfig();
  params.filter.grid_step = 1;
  params.segmenter.min_points = 400;  // the same area as 100 points at step 2
  rgbd::FrameSegmenter segmenter(params);
  const rgbd::Segmentation seg = segmenter.compute(scene.frame);
  EXPECT_EQ(seg.segments.size(), 2u);
  expectTwoBoxes(scene, seg, 2, 0.01f, 0.9, true);
}

TEST(SyntheticScene, PaperModeSeparatesTheBoxesFromEachOther) {
  // The report's literal path has no plane removal and no merging: the table
  // is a segment and, on this noise-free scene, each box face at its 90-degree
  // creases is its own segment. What must hold: no segment spans both boxes,
  // every box's largest face is found, and the values are sane.
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  rgbd::FrameSegmenter segmenter(rgbd::FrameSegmenterParams::fromConfig("", "", true));
  const rgbd::Segmentation seg = segmenter.compute(scene.frame);
  EXPECT_TRUE(seg.paper_mode);
  EXPECT_EQ(seg.label_step, 1);
  ASSERT_GE(seg.segments.size(), 3u);
  for (const auto& s : seg.segments) {
    EXPECT_TRUE(s.centroid.allFinite());
    EXPECT_TRUE(std::isnan(s.support_height));  // no plane is known in paper mode
    EXPECT_GE(s.bbox.x, 0);
    EXPECT_LE(s.bbox.br().x, 640);
    EXPECT_LE(s.bbox.br().y, 480);
  }
  const cv::Mat labels = rgbd::fullResolutionLabels(seg, scene.frame.depth);
  cv::Mat gt = scene.truth.clone();
  gt.setTo(20, scene.truth == 2);
  gt.setTo(30, scene.truth == 3);
  const rgbd::SegmentationScore score = rgbd::scoreSegmentation(labels, gt);
  EXPECT_EQ(score.under_segmented, 0);
  EXPECT_GE(score.weightedOverlap(), 0.3);
}

namespace {

/// Grid points of the segments that see the table (truth 1), and those that see a box.
std::pair<int, int> tableAndBoxPoints(const rgbd::synthetic::SyntheticScene& scene, const rgbd::Segmentation& seg) {
  int table = 0, box = 0;
  for (int r = 0; r < seg.labels.rows; ++r)
    for (int c = 0; c < seg.labels.cols; ++c) {
      if (!seg.labels.at<uint16_t>(r, c)) continue;
      const int what = scene.truth.at<uint16_t>(r * seg.label_step, c * seg.label_step);
      table += what == 1;
      box += what >= 2;
    }
  return {table, box};
}

}  // namespace

TEST(SyntheticScene, PlaneFootGoesWithTheTable) {
  // Where a box stands on the table the smoothed normals blend the two, so the table points around
  // its foot pass neither the plane's angle test nor stay apart from the box; the convexity pass
  // joins them to the box (the crease is smooth at the grid's scale). By their distance to the
  // removed plane they are the table's.
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  auto params = rgbd::FrameSegmenterParams::fromConfig();
  params.segmenter.convexity = true;
  params.segmenter.plane_foot_distance = 0;
  const auto [table_off, box_off] = tableAndBoxPoints(scene, rgbd::FrameSegmenter(params).compute(scene.frame));
  params.segmenter.plane_foot_distance = 0.004;
  const auto [table_on, box_on] = tableAndBoxPoints(scene, rgbd::FrameSegmenter(params).compute(scene.frame));
  EXPECT_GE(table_off, 10);  // measured 28 grid points
  EXPECT_EQ(table_on, 0);
  // The boxes' own foot (within 4 mm of the table) goes too: under 2% of their points (measured 1.6%).
  EXPECT_GE(box_on, 0.98 * box_off);
}

TEST(SyntheticScene, RejectsAPlaneFootFartherThanThePlane) {
  rgbd::SegmenterParams p;
  p.plane_foot_distance = -0.001;
  EXPECT_NE(p.problem().find("plane_foot_distance"), std::string::npos);
  p.plane_foot_distance = p.plane_distance * 2;  // the foot would reach past the plane's own inliers
  EXPECT_NE(p.problem().find("plane_foot_distance"), std::string::npos);
  p.plane_foot_distance = 0.004;
  EXPECT_EQ(p.problem(), "");
  for (int width : {0, 101}) {
    p.plane_foot_width = width;
    EXPECT_NE(p.problem().find("plane_foot_width"), std::string::npos) << width;
  }
  p.plane_foot_width = 1;
  EXPECT_EQ(p.problem(), "");
}
