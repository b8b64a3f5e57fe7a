#pragma once
// A COCO-trained YOLOX detector (YOLOX-Nano, Apache-2.0; ../shared/models/yolox-nano) run by
// OpenCV's dnn module on the CPU, as a source of evidence beside HOG. It returns, per input
// image, every anchor's decoded box and class scores (no threshold, no NMS: the caller decides
// what overlaps what) and the classification branch's last feature maps, which the segment
// evidence pools into an embedding.
//
// Pre-processing as the model's README gives it: BGR, raw 0..255 (no mean, no scale), the image
// letterboxed to the top-left of an input of multiples of 32 filled with 114.
#include <array>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

namespace rgbd::dnn {

/// COCO class indices (0-based, coco_classes.txt) of the bags.
inline constexpr int kCocoPerson = 0, kCocoBackpack = 24, kCocoHandbag = 26, kCocoSuitcase = 28;
inline constexpr int kCocoClasses = 80;
/// Strides of YOLOX's three output levels.
inline constexpr std::array<int, 3> kStrides{8, 16, 32};

struct CocoNetworkParams {
  std::string model_path;   ///< the ONNX file (yolox_nano.onnx)
  int threads = 1;          ///< cv::setNumThreads for the forward pass (0 = OpenCV's default)
};

/// One anchor of the output: its box in input pixels and its scores.
struct Anchor {
  cv::Rect2f box;           ///< input pixels (before undoing any letterbox)
  float objectness = 0;     ///< sigmoid
  const float* classes = nullptr;  ///< kCocoClasses sigmoid class probabilities (score = objectness * class)
  float score(int c) const { return objectness * classes[c]; }
};

/// The network's answer for one image of a batch.
struct CocoOutput {
  cv::Size input;                         ///< the input size the image was letterboxed into
  double scale = 1;                       ///< input pixels per image pixel (letterbox ratio)
  std::vector<Anchor> anchors;            ///< every anchor, stride 8 first (row-major), then 16, 32
  /// Per stride: the classification branch's last features, channels x rows x cols (CV_32F, 3-D).
  std::array<cv::Mat, 3> cls_features;
  cv::Mat rows;                           ///< owns the anchor rows (anchors x 85)
};

class CocoNetwork {
 public:
  /// Loads the model; throws std::runtime_error "model 'FILE': reason" when it is missing, does
  /// not load or is not a YOLOX graph (one output of 85 columns, three 80-class convolutions).
  explicit CocoNetwork(const CocoNetworkParams& params);

  /// Runs a batch of images (RGB, CV_8UC3, any size), each letterboxed into `input` (multiples
  /// of 32). Throws std::invalid_argument on an empty batch, a non-RGB image or a bad size.
  std::vector<CocoOutput> run(const std::vector<cv::Mat>& rgb_images, cv::Size input);

  const std::string& modelPath() const { return params_.model_path; }

 private:
  CocoNetworkParams params_;
  cv::dnn::Net net_;
  std::vector<std::string> outputs_;  ///< "output", then the three feature layers
};

/// Intersection over union of two boxes (0 when either is empty).
float iou(const cv::Rect2f& a, const cv::Rect2f& b);

}  // namespace rgbd::dnn
