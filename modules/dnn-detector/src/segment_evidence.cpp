#include "rgbd/dnn_detector/segment_evidence.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace rgbd::dnn {

namespace {

constexpr int kChannels = kEmbeddingLength / 4;
// A backpack's segment size, as the default model's shape term measured it on its calibration bags:
// log of the two largest extents (2 sqrt(eigenvalue), metres), mean and sd. The stage looks at the
// segments nearest it first.
constexpr double kBagLogExtent[2] = {-1.59, -1.93}, kBagLogExtentSd[2] = {0.20, 0.26};

// Per channel, the mean (or max) of a stride's features over the cells whose centre is in `box`
// (input pixels); the nearest cell when none is.
void poolBox(const cv::Mat& f, int stride, const cv::Rect2f& box, bool use_max, float* out) {
  const int channels = f.size[0], rows = f.size[1], cols = f.size[2];
  // Cell x's centre (x + 0.5) * stride lies in [box.x, box.br().x).
  const auto first = [stride](float lo) { return static_cast<int>(std::ceil(lo / stride - 0.5f)); };
  int x0 = std::max(0, first(box.x)), x1 = std::min(cols - 1, first(box.br().x) - 1);
  int y0 = std::max(0, first(box.y)), y1 = std::min(rows - 1, first(box.br().y) - 1);
  if (x1 < x0 || y1 < y0) {
    x0 = x1 = std::clamp(static_cast<int>((box.x + box.width / 2) / stride), 0, cols - 1);
    y0 = y1 = std::clamp(static_cast<int>((box.y + box.height / 2) / stride), 0, rows - 1);
  }
  const float n = static_cast<float>((x1 - x0 + 1) * (y1 - y0 + 1));
  for (int c = 0; c < channels; ++c) {
    const float* map = f.ptr<float>(c);
    float acc = use_max ? -1e30f : 0.0f;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) acc = use_max ? std::max(acc, map[y * cols + x]) : acc + map[y * cols + x];
    out[c] = use_max ? acc : acc / n;
  }
}

// Segments worth the network's time, nearest a bag's size first, at most max_segments.
std::vector<const Segment*> candidates(const Segmentation& seg, cv::Size frame, const EvidenceParams& p) {
  std::vector<const Segment*> out;
  const cv::Rect image(0, 0, frame.width, frame.height);
  for (const Segment& s : seg.segments) {
    const cv::Rect box = s.bbox & image;
    if (s.num_points < p.min_points || std::min(box.width, box.height) < p.min_side_px) continue;
    out.push_back(&s);
  }
  const auto misfit = [](const Segment* s) {
    double d2 = 0;
    for (int k = 0; k < 2; ++k) {
      const double z = (std::log(std::max(1e-3f, s->extent[k])) - kBagLogExtent[k]) / kBagLogExtentSd[k];
      d2 += z * z;
    }
    return d2;
  };
  std::stable_sort(out.begin(), out.end(), [&](const Segment* a, const Segment* b) { return misfit(a) < misfit(b); });
  if (out.size() > static_cast<size_t>(p.max_segments)) out.resize(static_cast<size_t>(p.max_segments));
  return out;
}

SegmentEvidence evidenceOf(const Segment& s, const cv::Rect& crop, const CocoOutput& out, double min_iou) {
  SegmentEvidence e;
  e.segment_id = s.id;
  e.crop = crop;
  const double k = out.scale;  // input pixels per crop pixel
  const cv::Rect2f box(static_cast<float>((s.bbox.x - crop.x) * k), static_cast<float>((s.bbox.y - crop.y) * k),
                       static_cast<float>(s.bbox.width * k), static_cast<float>(s.bbox.height * k));
  for (const Anchor& a : out.anchors) {
    if (iou(a.box, box) < min_iou) continue;
    e.backpack = std::max(e.backpack, a.score(kCocoBackpack));
    e.handbag = std::max(e.handbag, a.score(kCocoHandbag));
    e.suitcase = std::max(e.suitcase, a.score(kCocoSuitcase));
    e.person = std::max(e.person, a.score(kCocoPerson));
  }
  e.embedding.resize(kEmbeddingLength);
  for (int level = 0; level < 3; ++level)
    poolBox(out.cls_features[level], kStrides[level], box, false, e.embedding.data() + level * kChannels);
  poolBox(out.cls_features[1], kStrides[1], box, true, e.embedding.data() + 3 * kChannels);
  return e;
}

EvidenceParams checked(EvidenceParams p) {
  if (p.network.empty()) p.network = defaultNetworkPath();
  if (const std::string why = checkEvidenceParams(p); !why.empty()) throw std::invalid_argument(why);
  return p;
}

}  // namespace

std::string defaultNetworkPath() { return RGBD_DEFAULT_NETWORK; }

std::string checkEvidenceParams(const EvidenceParams& p) {
  if (p.crop_px < 32 || p.crop_px > 640 || p.crop_px % 32)
    return "crop_px must be a multiple of 32 in 32..640, got " + std::to_string(p.crop_px);
  if (!(p.context >= 1 && p.context <= 4)) return "context must be in [1, 4], got " + std::to_string(p.context);
  if (p.min_crop_px < 8) return "min_crop_px must be >= 8, got " + std::to_string(p.min_crop_px);
  if (p.min_points < 0) return "min_points must be >= 0, got " + std::to_string(p.min_points);
  if (p.min_side_px < 1) return "min_side_px must be >= 1, got " + std::to_string(p.min_side_px);
  if (p.max_segments < 1 || p.max_segments > 256) return "max_segments must be in 1..256, got " + std::to_string(p.max_segments);
  if (!(p.min_iou > 0 && p.min_iou < 1)) return "min_iou must be in (0, 1), got " + std::to_string(p.min_iou);
  if (p.batch < 1 || p.batch > 64) return "batch must be in 1..64, got " + std::to_string(p.batch);
  if (p.threads < 0 || p.threads > 64) return "threads must be in 0..64, got " + std::to_string(p.threads);
  return "";
}

cv::Rect cropSquare(const cv::Rect& box, double context, int min_crop_px) {
  const int side = std::max(min_crop_px, static_cast<int>(std::lround(context * std::max(box.width, box.height))));
  return {box.x + box.width / 2 - side / 2, box.y + box.height / 2 - side / 2, side, side};
}

cv::Mat cutCrop(const cv::Mat& rgb, const cv::Rect& crop) {
  const cv::Rect inside = crop & cv::Rect(0, 0, rgb.cols, rgb.rows);
  cv::Mat out(crop.size(), CV_8UC3, cv::Scalar::all(114));
  if (!inside.empty()) rgb(inside).copyTo(out(inside - crop.tl()));
  return out;
}

EvidenceExtractor::EvidenceExtractor(EvidenceParams params)
    : params_(checked(std::move(params))), network_({params_.network, params_.threads}) {}

std::string EvidenceExtractor::features() const {
  std::ostringstream s;
  s << std::filesystem::path(params_.network).filename().string() << " crop" << params_.crop_px << " context"
    << params_.context << " iou" << params_.min_iou << " cls8+16+32avg,16max";
  return s.str();
}

NetworkEvidence EvidenceExtractor::compute(const cv::Mat& rgb, const Segmentation& segmentation) {
  if (rgb.empty() || rgb.type() != CV_8UC3) throw std::invalid_argument("EvidenceExtractor: colour is not 8-bit RGB");
  NetworkEvidence e;
  e.utime = segmentation.utime;
  e.seq = segmentation.seq;
  e.network = std::filesystem::path(params_.network).filename().string();
  e.features = features();
  e.num_segments = static_cast<int>(segmentation.segments.size());
  const std::vector<const Segment*> segs = candidates(segmentation, rgb.size(), params_);
  const std::clock_t c0 = std::clock();
  // First pass: the crops; second: the network, a batch at a time; third: each segment's evidence.
  std::vector<cv::Rect> crops;
  std::vector<cv::Mat> images;
  for (const Segment* s : segs) {
    crops.push_back(cropSquare(s->bbox & cv::Rect(0, 0, rgb.cols, rgb.rows), params_.context, params_.min_crop_px));
    images.push_back(cutCrop(rgb, crops.back()));
  }
  for (size_t first = 0; first < images.size(); first += static_cast<size_t>(params_.batch)) {
    const size_t last = std::min(images.size(), first + static_cast<size_t>(params_.batch));
    const std::vector<cv::Mat> batch(images.begin() + static_cast<std::ptrdiff_t>(first),
                                     images.begin() + static_cast<std::ptrdiff_t>(last));
    const std::vector<CocoOutput> out = network_.run(batch, cv::Size(params_.crop_px, params_.crop_px));
    for (size_t i = first; i < last; ++i) e.segments.push_back(evidenceOf(*segs[i], crops[i], out[i - first], params_.min_iou));
  }
  e.network_ms = 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return e;
}

}  // namespace rgbd::dnn
