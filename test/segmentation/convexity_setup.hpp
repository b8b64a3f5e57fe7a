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
  return params;
}

}  // namespace rgbd::test
