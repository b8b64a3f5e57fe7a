// Scoring segments with a whitened-hog model: the canonical (resized, blurred) window grid,
// the window vectors, and the Scorer.
#include "rgbd/hog_detector/whitened.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace rgbd::whitened {

using hog::kBlockLength;
using hog::kCellSize;

// ---------------------------------------------------------------- scoring

SegmentDescription describe(const SegmentScore& score, const Segment& seg) {
  SegmentDescription d;
  d.z = score.hog;
  d.margin = score.margin;
  d.shape = shapeFeatures(seg);
  d.points = seg.num_points;
  d.depth_m = seg.centroid.z();
  d.radius_m = seg.radius;
  d.lab = seg.mean_lab;
  d.aspect = score.box.height > 0 ? static_cast<double>(score.box.width) / score.box.height : 1.0;
  return d;
}

hog::BlockGrid canonicalGrid(const hog::HogExtractor& extractor, const cv::Mat& color, const cv::Rect& box,
                             int box_cells, int margin_cells, double blur_sigma) {
  const int side = (box_cells + 2 * margin_cells) * kCellSize;
  const double fx = static_cast<double>(box.width) / (box_cells * kCellSize);
  const double fy = static_cast<double>(box.height) / (box_cells * kCellSize);
  const double x0 = box.x - margin_cells * kCellSize * fx, y0 = box.y - margin_cells * kCellSize * fy;
  const double x1 = x0 + side * fx, y1 = y0 + side * fy;
  const int ix0 = std::max(0, static_cast<int>(std::floor(x0))), iy0 = std::max(0, static_cast<int>(std::floor(y0)));
  const int ix1 = std::min(color.cols, static_cast<int>(std::ceil(x1)));
  const int iy1 = std::min(color.rows, static_cast<int>(std::ceil(y1)));
  if (ix1 <= ix0 || iy1 <= iy0) return {};
  int dx0 = std::clamp(static_cast<int>(std::lround((ix0 - x0) / fx)), 0, side - 1);
  int dx1 = std::clamp(static_cast<int>(std::lround((ix1 - x0) / fx)), dx0 + 1, side);
  int dy0 = std::clamp(static_cast<int>(std::lround((iy0 - y0) / fy)), 0, side - 1);
  int dy1 = std::clamp(static_cast<int>(std::lround((iy1 - y0) / fy)), dy0 + 1, side);
  cv::Mat part;
  const cv::Rect src(ix0, iy0, ix1 - ix0, iy1 - iy0);
  const cv::Size dst(dx1 - dx0, dy1 - dy0);
  const bool shrink = static_cast<double>(dst.area()) < src.area();
  cv::resize(color(src), part, dst, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Mat canonical;
  cv::copyMakeBorder(part, canonical, dy0, side - dy1, dx0, side - dx1, cv::BORDER_REPLICATE);
  return blurredGrid(extractor, canonical, blur_sigma);
}

hog::BlockGrid blurredGrid(const hog::HogExtractor& extractor, const cv::Mat& image, double blur_sigma) {
  if (!(blur_sigma > 0)) return extractor.compute(image);
  // The kernel is made once per sigma: cv::GaussianBlur builds its bit-exact kernel in soft
  // floating point on every call, which cost more than the HOG of a 80x80 window.
  thread_local double kernel_sigma = -1;
  thread_local cv::Mat kernel;
  if (blur_sigma != kernel_sigma) {
    const int half = std::max(1, static_cast<int>(std::ceil(3 * blur_sigma)));
    kernel = cv::getGaussianKernel(2 * half + 1, blur_sigma, CV_32F);
    kernel_sigma = blur_sigma;
  }
  cv::Mat blurred;
  cv::sepFilter2D(image, blurred, -1, kernel, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  return extractor.compute(blurred);
}

Eigen::VectorXf windowVector(const hog::BlockGrid& grid, int bx, int by, int blocks) {
  Eigen::VectorXf v(static_cast<Eigen::Index>(blocks) * blocks * kBlockLength);
  float* out = v.data();
  for (int y = 0; y < blocks; ++y)
    for (int x = 0; x < blocks; ++x) {
      const float* b = grid.block(bx + x, by + y);
      std::copy(b, b + kBlockLength, out);
      out += kBlockLength;
    }
  return v;
}

Scorer::Scorer(Model model, int terms, int min_segment_side_px)
    : model_(std::move(model)), terms_(terms), min_side_(std::max(1, min_segment_side_px)) {
  combiner_ = model_.combiner(terms_);
  if ((terms_ & kNetworkTerms) && model_.network.empty())
    throw std::invalid_argument("whitened-hog model has no network term for the terms '" + termsName(terms_) + "'");
  // Segments the network did not look at: the same terms without the network's (none left: the
  // combiner itself, which then has no term to lose).
  fallback_ = (terms_ & kNetworkTerms) && (terms_ & kAllTerms) ? model_.combiner(terms_ & kAllTerms) : combiner_;
  if (model_.templates.empty()) throw std::invalid_argument("whitened-hog model has no templates");
}

bool Scorer::scores(const NetworkEvidence& evidence) const {
  return (terms_ & kNetworkTerms) && evidence.features == model_.network.features;
}

SegmentScore Scorer::hogTerm(const cv::Mat& color, const cv::Rect& box) const {
  SegmentScore best;
  best.box = box;
  const int blocks = model_.blocksPerSide();
  for (double s : model_.box_scales) {
    const int box_cells = std::max(model_.window_cells, static_cast<int>(std::lround(model_.window_cells * s)));
    const hog::BlockGrid grid = canonicalGrid(extractor_, color, box, box_cells, model_.margin_cells, model_.blur_sigma);
    if (grid.empty()) continue;
    const int positions = grid.cols() - blocks + 1;  // square
    const double fx = static_cast<double>(box.width) / (box_cells * kCellSize);
    const double fy = static_cast<double>(box.height) / (box_cells * kCellSize);
    for (int cy = 0; cy < positions; ++cy)
      for (int cx = 0; cx < positions; ++cx) {
        const Eigen::VectorXf x = windowVector(grid, cx, cy, blocks);
        for (size_t t = 0; t < model_.templates.size(); ++t) {
          const Template& tp = model_.templates[t];
          const float z = (tp.w.dot(x) - tp.offset) / tp.norm;
          if (z > best.hog) {
            best.hog = z;
            best.template_index = static_cast<int>(t);
            best.box_scale = static_cast<float>(s);
            const double wx = box.x + (cx - model_.margin_cells) * kCellSize * fx;
            const double wy = box.y + (cy - model_.margin_cells) * kCellSize * fy;
            best.box = cv::Rect(static_cast<int>(std::lround(wx)), static_cast<int>(std::lround(wy)),
                                std::max(1, static_cast<int>(std::lround(model_.window_cells * kCellSize * fx))),
                                std::max(1, static_cast<int>(std::lround(model_.window_cells * kCellSize * fy))));
          }
        }
      }
  }
  return best;
}

std::vector<std::vector<int>> Scorer::colourHistograms(const cv::Mat& color, const Segmentation& seg) {
  std::vector<std::vector<int>> out(seg.segments.size(), std::vector<int>(kColourBins, 0));
  if (seg.labels.empty() || seg.labels.type() != CV_16UC1 || color.empty()) return out;
  const int step = std::max(1, seg.label_step);
  int max_id = 0;
  for (const Segment& s : seg.segments) max_id = std::max(max_id, s.id);
  std::vector<int> slot(static_cast<size_t>(max_id) + 1, -1);
  for (size_t i = 0; i < seg.segments.size(); ++i)
    if (seg.segments[i].id > 0) slot[seg.segments[i].id] = static_cast<int>(i);
  // The colour image sampled on the label grid, converted to L*a*b* once.
  cv::Mat sampled(seg.labels.rows, seg.labels.cols, CV_8UC3);
  for (int y = 0; y < sampled.rows; ++y)
    for (int x = 0; x < sampled.cols; ++x) {
      const int fx = std::min(x * step + step / 2, color.cols - 1), fy = std::min(y * step + step / 2, color.rows - 1);
      sampled.at<cv::Vec3b>(y, x) = color.channels() == 3 ? color.at<cv::Vec3b>(fy, fx)
                                                          : cv::Vec3b::all(color.at<uint8_t>(fy, fx));
    }
  cv::Mat lab;
  cv::cvtColor(sampled, lab, cv::COLOR_RGB2Lab);
  for (int y = 0; y < lab.rows; ++y) {
    const uint16_t* l = seg.labels.ptr<uint16_t>(y);
    const cv::Vec3b* c = lab.ptr<cv::Vec3b>(y);
    for (int x = 0; x < lab.cols; ++x)
      if (l[x] > 0 && l[x] <= max_id && slot[l[x]] >= 0) ++out[slot[l[x]]][colourBin(c[x])];
  }
  return out;
}

std::vector<SegmentScore> Scorer::score(const cv::Mat& color, const Segmentation& segmentation,
                                        const NetworkEvidence* evidence) const {
  const NetworkEvidence* usable = evidence && scores(*evidence) ? evidence : nullptr;
  std::vector<SegmentScore> out;
  std::vector<const Segment*> scored;  // out[i]'s segment
  const cv::Rect frame(0, 0, color.cols, color.rows);
  std::vector<std::vector<int>> hist;
  if (terms_ & kColourTerm) hist = colourHistograms(color, segmentation);
  for (size_t i = 0; i < segmentation.segments.size(); ++i) {
    const Segment& seg = segmentation.segments[i];
    const cv::Rect box = seg.bbox & frame;
    if (box.empty() || std::min(box.width, box.height) < min_side_) continue;
    if (seg.num_points < model_.min_segment_points) continue;
    SegmentScore s;
    if (terms_ & kHogTerm) {
      s = hogTerm(color, box);
    } else {
      s.hog = 0;
      s.box = box;
    }
    s.segment_id = seg.id;
    if (terms_ & kShapeTerm) {
      const auto f = shapeFeatures(seg);
      double sum = 0;
      for (size_t k = 0; k < model_.shape.size() && k < f.size(); ++k) sum += model_.shape[k](f[k]);
      s.shape = static_cast<float>(sum);
    }
    if (terms_ & kColourTerm) {
      double sum = 0;
      int n = 0;
      for (int b = 0; b < kColourBins; ++b) {
        sum += hist[i][b] * model_.colour_llr[b];
        n += hist[i][b];
      }
      s.colour = n > 0 ? static_cast<float>(sum / n) : 0.0f;
    }
    if (const SegmentEvidence* e = usable ? usable->find(seg.id) : nullptr) {
      s.network = true;
      s.net = model_.network.featuresOf(*e);
    }
    out.push_back(s);
    scored.push_back(&seg);
  }
  // The frame context needs every segment's z first.
  std::vector<cv::Rect> boxes;
  std::vector<double> z;
  for (const SegmentScore& s : out) boxes.push_back(s.box), z.push_back(s.hog);
  const std::vector<double> margins = frameMargins(boxes, z);
  for (size_t i = 0; i < out.size(); ++i) {
    SegmentScore& s = out[i];
    s.margin = (terms_ & kHogTerm) ? static_cast<float>(margins[i]) : 0.0f;
    // A frame with the network's evidence: the segments it looked at (the bag-sized ones) are scored
    // with its terms, the others are not candidates. A frame without: the combiner without them.
    const bool with_network = (terms_ & kNetworkTerms) && usable;
    const Combiner& c = with_network ? combiner_ : fallback_;
    if ((with_network && !s.network) || ((terms_ & kNetworkTerms) && !(terms_ & kAllTerms) && !usable)) {
      s.logit = -1e300;  // not a candidate
    } else if (c.forest.empty()) {
      s.logit = c.logit(s.hog, s.shape, s.colour, s.margin, s.net);
    } else {
      s.logit = forestLogit(c.forest.predict(forestInput(c.terms, describe(s, *scored[i]))));
    }
    s.threshold_logit = logitOf(c.threshold);
    s.probability = static_cast<float>(1.0 / (1.0 + std::exp(-s.logit)));
  }
  return out;
}

}  // namespace rgbd::whitened
