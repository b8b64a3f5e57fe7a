#include "rgbd/segmenter/pcl_comparators.hpp"

#include <pcl/features/integral_image_normal.h>
#include <pcl/segmentation/euclidean_cluster_comparator.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/organized_connected_component_segmentation.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <set>

namespace rgbd {
namespace {

using PointT = pcl::PointXYZRGBA;

pcl::PointCloud<PointT>::Ptr organizedCloud(const RgbdFrame& f) {
  pcl::PointCloud<PointT>::Ptr cloud(new pcl::PointCloud<PointT>(f.depth.cols, f.depth.rows));
  cloud->is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < f.depth.rows; ++r) {
    for (int c = 0; c < f.depth.cols; ++c) {
      PointT& p = (*cloud)(c, r);
      const uint16_t d = f.depth.at<uint16_t>(r, c);
      if (!d) {
        p.x = p.y = p.z = nan;
      } else {
        const Eigen::Vector3f x = f.camera.backProject(c, r, d * 0.001);
        p.x = x.x();
        p.y = x.y();
        p.z = x.z();
      }
      const cv::Vec3b rgb = f.color.empty() ? cv::Vec3b(128, 128, 128) : f.color.at<cv::Vec3b>(r, c);
      p.r = rgb[0];
      p.g = rgb[1];
      p.b = rgb[2];
      p.a = 255;
    }
  }
  return cloud;
}

}  // namespace

cv::Mat pclOrganizedSegmentation(const RgbdFrame& frame) {
  cv::Mat out = cv::Mat::zeros(frame.depth.rows, frame.depth.cols, CV_16UC1);
  if (frame.depth.rows < 2 || frame.depth.cols < 2) return out;
  const auto cloud = organizedCloud(frame);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::IntegralImageNormalEstimation<PointT, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
  ne.setMaxDepthChangeFactor(0.02f);
  ne.setNormalSmoothingSize(20.0f);
  ne.setInputCloud(cloud);
  ne.compute(*normals);

  pcl::OrganizedMultiPlaneSegmentation<PointT, pcl::Normal, pcl::Label> mps;
  mps.setMinInliers(10000);
  mps.setAngularThreshold(0.017453 * 2.0);  // 2 degrees
  mps.setDistanceThreshold(0.02);          // metres
  mps.setInputNormals(normals);
  mps.setInputCloud(cloud);
  std::vector<pcl::PlanarRegion<PointT>, Eigen::aligned_allocator<pcl::PlanarRegion<PointT>>> regions;
  std::vector<pcl::ModelCoefficients> coefficients;
  std::vector<pcl::PointIndices> inliers, label_indices, boundary_indices;
  pcl::PointCloud<pcl::Label>::Ptr labels(new pcl::PointCloud<pcl::Label>);
  mps.segmentAndRefine(regions, coefficients, inliers, labels, label_indices, boundary_indices);

  std::set<std::uint32_t> plane_labels;
  for (size_t i = 0; i < label_indices.size(); ++i)
    if (label_indices[i].indices.size() > 10000) plane_labels.insert(static_cast<std::uint32_t>(i));
  // The set PCL 1.13 wants is the labels to cluster (its test is inverted).
  auto keep = std::make_shared<std::set<std::uint32_t>>();
  for (const auto& l : labels->points)
    if (!plane_labels.count(l.label)) keep->insert(l.label);

  auto comparator = std::make_shared<pcl::EuclideanClusterComparator<PointT, pcl::Label>>();
  comparator->setInputCloud(cloud);
  comparator->setLabels(labels);
  comparator->setExcludeLabels(keep);
  comparator->setDistanceThreshold(0.01f, false);
  pcl::PointCloud<pcl::Label> cluster_labels;  // fresh every call (segment() does not reset it)
  std::vector<pcl::PointIndices> clusters;
  pcl::OrganizedConnectedComponentSegmentation<PointT, pcl::Label> seg(comparator);
  seg.setInputCloud(cloud);
  seg.segment(cluster_labels, clusters);
  uint16_t id = 0;
  for (const auto& cl : clusters) {
    if (cl.indices.size() < 1000 || id == 65535) continue;
    ++id;
    for (int i : cl.indices) out.at<uint16_t>(i / frame.depth.cols, i % frame.depth.cols) = id;
  }
  return out;
}

cv::Mat pclLccpSegmentation(const RgbdFrame& frame) {
  cv::Mat out = cv::Mat::zeros(frame.depth.rows, frame.depth.cols, CV_16UC1);
  // The organized cloud with its NaNs, so the labelled cloud comes back per pixel.
  const auto cloud = organizedCloud(frame);
  if (cv::countNonZero(frame.depth) < 10) return out;
  const float voxel = 0.0075f, seed = 0.03f;
  pcl::SupervoxelClustering<PointT> super(voxel, seed);
  super.setUseSingleCameraTransform(true);  // voxels grow with depth, as the Kinect's noise does
  super.setInputCloud(cloud);
  super.setColorImportance(0.0f);
  super.setSpatialImportance(1.0f);
  super.setNormalImportance(4.0f);
  std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr> supervoxels;
  super.extract(supervoxels);
  if (supervoxels.empty()) return out;
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  super.getSupervoxelAdjacency(adjacency);
  pcl::LCCPSegmentation<PointT> lccp;
  lccp.setConcavityToleranceThreshold(10.0f);
  lccp.setSanityCheck(true);
  lccp.setSmoothnessCheck(true, voxel, seed, 0.1f);
  lccp.setKFactor(0);
  lccp.setInputSupervoxels(supervoxels, adjacency);
  lccp.setMinSegmentSize(3);
  lccp.segment();
  pcl::PointCloud<pcl::PointXYZL>::Ptr labeled = super.getLabeledCloud();
  lccp.relabelCloud(*labeled);
  std::map<std::uint32_t, uint16_t> ids;
  const size_t n = std::min(labeled->size(), static_cast<size_t>(out.total()));
  for (size_t i = 0; i < n; ++i) {
    const std::uint32_t l = labeled->points[i].label;
    if (!l || !std::isfinite(cloud->points[i].z)) continue;
    auto it = ids.find(l);
    if (it == ids.end()) {
      if (ids.size() >= 65535) continue;
      it = ids.emplace(l, static_cast<uint16_t>(ids.size() + 1)).first;
    }
    out.at<uint16_t>(static_cast<int>(i) / frame.depth.cols, static_cast<int>(i) % frame.depth.cols) = it->second;
  }
  return out;
}

}  // namespace rgbd
