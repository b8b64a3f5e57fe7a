#pragma once
#include <string>
#include <vector>

#include "rgbd/pipeline/frame_segmenter.hpp"

/// rgbd-train-detector --evaluate (train_evaluate.cpp); returns the exit code.
int evaluate(const std::string& model_path, const std::string& terms, double threshold,
             const std::vector<std::string>& dirs, const rgbd::FrameSegmenterParams& segmenter_params, int min_side,
             bool per_frame);
