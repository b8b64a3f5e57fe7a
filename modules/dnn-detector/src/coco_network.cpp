#include "rgbd/dnn_detector/coco_network.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace rgbd::dnn {

namespace {

constexpr int kRowLength = 5 + kCocoClasses;  // tx, ty, tw, th, obj, classes
constexpr float kPad = 114.0f;

// The layers run() reads, found from the graph (so that a re-export with other node names still
// loads), per level largest map (stride 8) first:
//  - the head's per-level outputs, [reg 4, objectness, 80 classes] x rows x cols with the batch
//    dimension intact (the graph's final Reshape folds a batch into one image: unusable for N > 1);
//  - the classification features, the inputs of the convolutions that map to the 80 classes.
struct HeadLayers {
  std::vector<std::string> levels, features;
};
HeadLayers headLayers(cv::dnn::Net& net) {
  const cv::dnn::MatShape probe{1, 3, 416, 416};
  std::vector<std::pair<int, std::string>> levels, features;  // (map rows, layer name)
  for (const std::string& name : net.getLayerNames()) {
    const int id = net.getLayerId(name);
    const std::string type = net.getLayer(id)->type;
    if (type != "Convolution" && type != "Concat") continue;
    std::vector<cv::dnn::MatShape> in, out;
    net.getLayerShapes(probe, id, in, out);
    if (out.size() != 1 || out[0].size() != 4) continue;
    if (type == "Concat" && out[0][1] == kRowLength) levels.emplace_back(out[0][2], name);
    if (type != "Convolution" || out[0][1] != kCocoClasses) continue;
    const auto inputs = net.getLayerInputs(id);
    if (inputs.size() == 1) features.emplace_back(out[0][2], inputs[0]->name);
  }
  const auto by_size = [](const auto& a, const auto& b) { return a.first > b.first; };
  std::sort(levels.begin(), levels.end(), by_size);
  std::sort(features.begin(), features.end(), by_size);
  HeadLayers h;
  for (const auto& l : levels) h.levels.push_back(l.second);
  for (const auto& f : features) h.features.push_back(f.second);
  return h;
}

// First pass of run(): the image resized by r into the top-left of an input filled with 114, BGR.
cv::Mat letterbox(const cv::Mat& rgb, cv::Size input, double& r) {
  r = std::min(static_cast<double>(input.width) / rgb.cols, static_cast<double>(input.height) / rgb.rows);
  const cv::Size scaled(std::max(1, static_cast<int>(rgb.cols * r)), std::max(1, static_cast<int>(rgb.rows * r)));
  cv::Mat canvas(input, CV_8UC3, cv::Scalar::all(kPad));
  cv::Mat resized;
  cv::resize(rgb, resized, scaled, 0, 0, cv::INTER_LINEAR);
  cv::cvtColor(resized, canvas(cv::Rect(cv::Point(0, 0), scaled)), cv::COLOR_RGB2BGR);
  return canvas;
}

// Second pass: one image's rows (anchors x 85, stride 8 first, row-major) gathered from the three
// level maps of a batch, and decoded (YOLOX: centre = (t + grid) * stride, size = exp(t) * stride).
cv::Mat gatherRows(const std::vector<cv::Mat>& levels, int image) {
  int n = 0;
  for (const cv::Mat& l : levels) n += l.size[2] * l.size[3];
  cv::Mat rows(n, kRowLength, CV_32F);
  int row = 0;
  for (const cv::Mat& l : levels) {
    const int cells = l.size[2] * l.size[3];
    const float* base = l.ptr<float>(image);
    for (int c = 0; c < kRowLength; ++c) {
      const float* channel = base + static_cast<size_t>(c) * cells;
      for (int k = 0; k < cells; ++k) rows.at<float>(row + k, c) = channel[k];
    }
    row += cells;
  }
  return rows;
}

std::vector<Anchor> decode(const cv::Mat& rows, const std::vector<cv::Mat>& levels) {
  std::vector<Anchor> anchors;
  anchors.reserve(static_cast<size_t>(rows.rows));
  int row = 0;
  for (size_t level = 0; level < levels.size(); ++level) {
    const int s = kStrides[level], gh = levels[level].size[2], gw = levels[level].size[3];
    for (int gy = 0; gy < gh; ++gy)
      for (int gx = 0; gx < gw; ++gx, ++row) {
        const float* p = rows.ptr<float>(row);
        const float cx = (p[0] + gx) * s, cy = (p[1] + gy) * s;
        const float w = std::exp(p[2]) * s, h = std::exp(p[3]) * s;
        Anchor a;
        a.box = cv::Rect2f(cx - w / 2, cy - h / 2, w, h);
        a.objectness = p[4];
        a.classes = p + 5;
        anchors.push_back(a);
      }
  }
  return anchors;
}

}  // namespace

float iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const float inter = (a & b).area();
  const float uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0f;
}

CocoNetwork::CocoNetwork(const CocoNetworkParams& params) : params_(params) {
  const std::string what = "model '" + params.model_path + "': ";
  if (params.model_path.empty()) throw std::runtime_error("model '': no network file given");
  if (!std::filesystem::is_regular_file(params.model_path)) throw std::runtime_error(what + "no such file");
  try {
    net_ = cv::dnn::readNet(params.model_path);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(what + "does not load (" + e.err + ")");
  }
  if (net_.empty()) throw std::runtime_error(what + "does not load");
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  HeadLayers head;
  try {
    head = headLayers(net_);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(what + "is not a YOLOX graph (" + e.err + ")");
  }
  if (head.levels.size() != 3 || head.features.size() != 3)
    throw std::runtime_error(what + "is not a YOLOX graph (want 3 head levels of 85 channels and 3 class "
                             "convolutions, found " + std::to_string(head.levels.size()) + " and " +
                             std::to_string(head.features.size()) + ")");
  outputs_ = head.levels;
  outputs_.insert(outputs_.end(), head.features.begin(), head.features.end());
}

std::vector<CocoOutput> CocoNetwork::run(const std::vector<cv::Mat>& rgb_images, cv::Size input) {
  if (rgb_images.empty()) throw std::invalid_argument("CocoNetwork::run: empty batch");
  if (input.width < 32 || input.height < 32 || input.width % 32 || input.height % 32)
    throw std::invalid_argument("CocoNetwork::run: input " + std::to_string(input.width) + "x" +
                                std::to_string(input.height) + " is not a multiple of 32");
  std::vector<CocoOutput> results(rgb_images.size());
  std::vector<cv::Mat> canvases;
  for (size_t i = 0; i < rgb_images.size(); ++i) {
    const cv::Mat& img = rgb_images[i];
    if (img.empty() || img.type() != CV_8UC3) throw std::invalid_argument("CocoNetwork::run: image is not 8-bit RGB");
    results[i].input = input;
    canvases.push_back(letterbox(img, input, results[i].scale));
  }
  if (params_.threads > 0) cv::setNumThreads(params_.threads);
  net_.setInput(cv::dnn::blobFromImages(canvases, 1.0, input, cv::Scalar(), false, false));
  std::vector<cv::Mat> outs;
  net_.forward(outs, outputs_);
  // outs[0..2]: batch x 85 x rows x cols per level; outs[3..5]: batch x 64 x rows x cols.
  const std::vector<cv::Mat> levels(outs.begin(), outs.begin() + 3);
  for (size_t i = 0; i < results.size(); ++i) {
    CocoOutput& r = results[i];
    r.rows = gatherRows(levels, static_cast<int>(i));
    r.anchors = decode(r.rows, levels);
    for (int level = 0; level < 3; ++level) {
      const cv::Mat& f = outs[3 + level];
      const int dims[3] = {f.size[1], f.size[2], f.size[3]};
      r.cls_features[level] = cv::Mat(3, dims, CV_32F, const_cast<float*>(f.ptr<float>(static_cast<int>(i)))).clone();
    }
  }
  return results;
}

}  // namespace rgbd::dnn
