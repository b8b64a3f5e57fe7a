#pragma once
// PCL's own segmentations, run on the same frames as comparators for
// rgbd-segment-eval and the benchmarks. Both return a CV_16UC1 label image on
// the frame grid (0 = none).
#include <opencv2/core.hpp>

#include "rgbd/frame_codec.hpp"

namespace rgbd {

/// PCL's organized segmentation demo: IntegralImageNormalEstimation,
/// OrganizedMultiPlaneSegmentation::segmentAndRefine (planes of >= 10000
/// points), then OrganizedConnectedComponentSegmentation with a
/// EuclideanClusterComparator (1 cm, depth-dependent) over the non-plane
/// points; clusters of >= 1000 points. The comparator's exclude set works
/// backwards in PCL 1.13, so it is given the labels to keep (FACTS.md).
cv::Mat pclOrganizedSegmentation(const RgbdFrame& frame);

/// PCL's LCCP in its strongest set-up on mOSD (FACTS.md, issue #16): the
/// organized cloud with its NaNs (labels per pixel); SupervoxelClustering
/// (voxel 0.0075 m, seed 0.03 m, single-camera transform, importance colour 0,
/// spatial 1, normal 4); LCCPSegmentation (concavity tolerance 10 degrees,
/// sanity check on, smoothness check (voxel, seed, 0.1), k-factor 0, minimum
/// segment size 3 supervoxels).
cv::Mat pclLccpSegmentation(const RgbdFrame& frame);

}  // namespace rgbd
