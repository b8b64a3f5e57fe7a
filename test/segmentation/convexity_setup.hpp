#pragma once
// "The convexity set-up" of modules/segmenter/README.md: config/segmenter.yaml with the convexity
// pass for segmentation alone (the default stays merge mode for the detector).
#include "rgbd/pipeline/frame_segmenter.hpp"

namespace rgbd::test {

inline FrameSegmenterParams convexitySetUp() {
  auto params = FrameSegmenterParams::fromConfig();
  params.segmenter.convexity = true;
  params.segmenter.grid_concavity = 0.04;
  params.segmenter.plane_foot_distance = 0.004;
  params.segmenter.min_points = 40;
  params.segmenter.plane_face_skips = 1;
  return params;
}

/// The set-up for segmentation alone: clipped patches widened (mOSD dev 0.956 -> 0.960; the detector's
/// cross-validation on it goes from 0.375 to 0.338 found, docs/RESULTS.md).
inline FrameSegmenterParams convexitySegmentationSetUp() {
  auto params = convexitySetUp();
  params.segmenter.convex_patch_support = 5;
  return params;
}

}  // namespace rgbd::test
