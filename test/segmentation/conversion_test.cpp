// point_cloud_t <-> FilteredCloud, and Segmentation -> segment_list_t, through real LCM encoding.
#include <gtest/gtest.h>

#include <cmath>

#include "rgbd/cloud_codec.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/point_cloud_t.hpp"
#include "rgbd/segment_list_t.hpp"
#include "synthetic_scene.hpp"

namespace {

template <class T>
T roundTrip(const T& msg) {
  std::vector<uint8_t> buf(msg.getEncodedSize());
  EXPECT_EQ(msg.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  T out;
  const std::string why = rgbd::decodeAndValidate(buf.data(), buf.size(), out);
  EXPECT_EQ(why, "");
  return out;
}

}  // namespace

TEST(Conversion, OrganizedCloudSurvivesTheMessage) {
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  rgbd::RgbdFrame frame = scene.frame;
  frame.seq = 42;
  frame.utime = 1700000000000000;
  const rgbd::FilteredCloud cloud = rgbd::CloudFilter(rgbd::CloudFilterParams{}).compute(frame);
  for (const auto encoding : {rgbd::CloudEncoding::kGrid, rgbd::CloudEncoding::kFloat}) {
    const bool grid = encoding == rgbd::CloudEncoding::kGrid;
    SCOPED_TRACE(grid ? "grid encoding" : "float encoding");
    const rgbd::point_cloud_t msg = roundTrip(rgbd::toMessage(cloud, encoding));
    EXPECT_EQ(msg.encoding, grid ? int8_t{rgbd::point_cloud_t::ENCODING_GRID} : int8_t{rgbd::point_cloud_t::ENCODING_FLOAT});
    EXPECT_EQ(msg.seq, 42);
    EXPECT_EQ(msg.utime, 1700000000000000);
    EXPECT_EQ(msg.width, 320);
    EXPECT_EQ(msg.height, 240);
    EXPECT_EQ(msg.grid_step, 2);
    EXPECT_EQ(grid ? msg.num_packed_normals : msg.num_normals, msg.num_points);
    EXPECT_LT(msg.getEncodedSize(), (grid ? 14 : 28) * 320 * 240 + 1000) << "bytes a point of the encoding";
    const rgbd::FilteredCloud back = rgbd::fromMessage(msg);
    ASSERT_EQ(back.cloud->size(), cloud.cloud->size());
    EXPECT_EQ(back.grid_step, 2);
    int finite = 0;
    for (size_t i = 0; i < cloud.cloud->size(); ++i) {
      const auto& a = cloud.cloud->points[i];
      const auto& b = back.cloud->points[i];
      if (!std::isfinite(a.z)) {
        EXPECT_FALSE(std::isfinite(b.z));
        continue;
      }
      ++finite;
      // x and y of the grid encoding are recomputed with the filter's own arithmetic: exact.
      ASSERT_EQ(a.x, b.x) << i;
      ASSERT_EQ(a.y, b.y) << i;
      ASSERT_EQ(a.z, b.z) << i;
      EXPECT_EQ(a.rgba & 0xFFFFFFu, b.rgba);
      if (std::isfinite(a.normal_x)) {
        const float tol = grid ? 2e-5f : 0.0f;
        EXPECT_NEAR(a.normal_x, b.normal_x, tol);
        EXPECT_NEAR(a.normal_y, b.normal_y, tol);
        EXPECT_NEAR(a.normal_z, b.normal_z, tol);
      } else {
        EXPECT_FALSE(std::isfinite(b.normal_x));
      }
    }
    EXPECT_GT(finite, 20000);  // the table and boxes fill the lower half
    // Segmenting the received cloud gives the same result as the local one.
    rgbd::Segmenter seg(rgbd::FrameSegmenterParams::fromConfig().segmenter);
    const rgbd::Segmentation s1 = seg.compute(cloud), s2 = seg.compute(back);
    ASSERT_EQ(s1.segments.size(), s2.segments.size());
    for (size_t k = 0; k < s1.segments.size(); ++k) EXPECT_EQ(s1.segments[k].num_points, s2.segments[k].num_points);
    EXPECT_EQ(cv::countNonZero(s1.labels != s2.labels), 0) << "label images differ";
    const rgbd::segment_list_t list = roundTrip(rgbd::toMessage(s2));
    EXPECT_EQ(list.num_segments, static_cast<int>(s1.segments.size()));
    EXPECT_EQ(list.seq, 42);
    EXPECT_EQ(list.label_step, 2);
  }
}

TEST(Conversion, GridEncodingFallsBackToFloatWhenXYDoNotFollowFromZ) {
  const auto scene = rgbd::synthetic::makeTwoBoxScene(160, 120);
  rgbd::FilteredCloud cloud = rgbd::CloudFilter(rgbd::CloudFilterParams{}).compute(scene.frame);
  for (auto& p : cloud.cloud->points)
    if (std::isfinite(p.z)) {
      p.x += 0.001f;  // e.g. a cloud from a tool that moved its points
      break;
    }
  const rgbd::point_cloud_t msg = roundTrip(rgbd::toMessage(cloud, rgbd::CloudEncoding::kGrid));
  EXPECT_EQ(msg.encoding, int8_t{rgbd::point_cloud_t::ENCODING_FLOAT});
  EXPECT_EQ(msg.num_xy, msg.num_points);
}

TEST(Conversion, ReusedBuffersGiveTheSameCloud) {
  // The nodes keep one FilteredCloud and one message from frame to frame.
  const auto a = rgbd::synthetic::makeTwoBoxScene();
  const auto b = rgbd::synthetic::makeTwoBoxScene(160, 120);
  const rgbd::CloudFilter filter{rgbd::CloudFilterParams{}};
  rgbd::FilteredCloud reused;
  rgbd::point_cloud_t msg;
  rgbd::FilteredCloud back;
  for (const auto* scene : {&a, &b, &a}) {
    filter.compute(scene->frame, reused);
    const rgbd::FilteredCloud fresh = filter.compute(scene->frame);
    ASSERT_EQ(reused.cloud->size(), fresh.cloud->size());
    rgbd::toMessage(reused, msg);
    rgbd::fromMessage(roundTrip(msg), back);
    ASSERT_EQ(back.cloud->size(), fresh.cloud->size());
    for (size_t i = 0; i < fresh.cloud->size(); ++i) {
      const auto& p = fresh.cloud->points[i];
      const auto& q = reused.cloud->points[i];
      const auto& r = back.cloud->points[i];
      if (!std::isfinite(p.z)) {
        ASSERT_FALSE(std::isfinite(q.z));
        ASSERT_FALSE(std::isfinite(r.z));
        continue;
      }
      ASSERT_EQ(p.x, q.x);
      ASSERT_TRUE(p.normal_z == q.normal_z || (std::isnan(p.normal_z) && std::isnan(q.normal_z))) << i;
      ASSERT_EQ(p.x, r.x);
      ASSERT_EQ(p.rgba & 0xFFFFFFu, r.rgba);
    }
  }
}

TEST(Conversion, UnorganizedCloudHasNoNaN) {
  const auto scene = rgbd::synthetic::makeTwoBoxScene(160, 120);
  rgbd::CloudFilterParams p;
  p.paper_mode = true;
  const rgbd::FilteredCloud cloud = rgbd::CloudFilter(p).compute(scene.frame);
  ASSERT_GT(cloud.cloud->size(), 100u);
  const rgbd::point_cloud_t msg = roundTrip(rgbd::toMessage(cloud));
  EXPECT_EQ(msg.height, 1);
  EXPECT_EQ(msg.grid_step, 0);
  EXPECT_EQ(msg.filter_mode, int8_t{rgbd::point_cloud_t::MODE_PAPER});
  for (int i = 0; i < msg.num_points; ++i) ASSERT_TRUE(std::isfinite(msg.z[i]));
  const rgbd::FilteredCloud back = rgbd::fromMessage(msg);
  EXPECT_FALSE(back.organized());
  EXPECT_TRUE(back.paper_mode);
}

TEST(Conversion, InconsistentMessageIsRejected) {
  rgbd::point_cloud_t msg;
  msg.num_points = 3;
  msg.width = 3;
  msg.height = 1;
  msg.x.resize(2);
  EXPECT_THROW(rgbd::fromMessage(msg), std::invalid_argument);
}
