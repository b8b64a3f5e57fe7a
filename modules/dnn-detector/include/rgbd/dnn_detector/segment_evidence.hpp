#pragma once
// The network's evidence about a frame's segments: each segment's box, squared and enlarged by
// `context`, is cut out of the colour image and resized to the network's input, so that a bag
// 30 pixels tall at 4 m is seen at the resolution the network was trained on. Per segment:
//  - class scores: of the network's boxes in the crop whose IoU with the segment's box is at
//    least min_iou, the highest backpack, handbag, suitcase and person scores;
//  - an embedding: the classification branch's last features (64 channels at strides 8, 16 and
//    32) averaged over the cells whose centres lie in the segment's box, and their maximum at
//    stride 16: 256 floats that a linear model of hog-detector's scores.
#include <string>

#include "rgbd/dnn_detector/coco_network.hpp"
#include "rgbd/network_evidence.hpp"
#include "rgbd/segmentation.hpp"

namespace rgbd::dnn {

struct EvidenceParams {
  std::string network;        ///< the ONNX file ("" = defaultNetworkPath())
  int crop_px = 128;          ///< the network's input side for a crop (a multiple of 32)
  double context = 1.6;       ///< crop side = context x the longer side of the segment's box
  int min_crop_px = 32;       ///< crops are at least this many frame pixels wide
  int min_points = 100;       ///< segments of fewer cloud points are not looked at
  int min_side_px = 12;       ///< nor those whose box (inside the frame) is thinner than this (pixels)
  int max_segments = 8;       ///< at most this many a frame: those nearest a backpack's size first (two largest extents)
  double min_iou = 0.3;       ///< a network box speaks for a segment when it overlaps the segment's box this much
  int batch = 4;              ///< crops per forward pass
  int threads = 1;            ///< OpenCV threads for the forward pass
};

/// The build's network: RGBD_DEFAULT_NETWORK (the shared YOLOX-Nano, or the installed copy).
std::string defaultNetworkPath();
/// One-line reason when a parameter is out of range, "" when all are good.
std::string checkEvidenceParams(const EvidenceParams& p);

/// The embedding's length: 3 strides averaged + stride 16's maximum, 64 channels each.
inline constexpr int kEmbeddingLength = 4 * 64;

class EvidenceExtractor {
 public:
  /// Loads the network; throws std::invalid_argument on a bad parameter and std::runtime_error
  /// "model 'FILE': reason" when the network is missing or does not load.
  explicit EvidenceExtractor(EvidenceParams params);

  /// The evidence of the frame's segments (colour RGB; the segmentation of the same frame).
  NetworkEvidence compute(const cv::Mat& rgb, const Segmentation& segmentation);

  /// How the evidence is made, e.g. "yolox_nano.onnx crop128 context1.6 iou0.3 cls8+16+32avg,16max":
  /// a model trained on evidence made otherwise does not score it.
  std::string features() const;
  const EvidenceParams& params() const { return params_; }

 private:
  EvidenceParams params_;
  CocoNetwork network_;
};

/// The square crop of a box: side = max(min_crop_px, context x longer side), centred on the box.
cv::Rect cropSquare(const cv::Rect& box, double context, int min_crop_px);
/// The crop's pixels, with 114 (the network's padding grey) where it leaves the image.
cv::Mat cutCrop(const cv::Mat& rgb, const cv::Rect& crop);

}  // namespace rgbd::dnn
