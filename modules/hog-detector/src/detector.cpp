#include "rgbd/hog_detector/detector.hpp"

#include "rgbd/config.hpp"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace rgbd {

using hog::kCellSize;

std::vector<DetectionMethod> allMethods() {
  return {DetectionMethod::kImageOnly, DetectionMethod::kMultiScale, DetectionMethod::kSingleScale,
          DetectionMethod::kTargetScaling};
}

std::string defaultModelPath() {
  if (const char* env = std::getenv("RGBD_DEFAULT_MODEL"); env && *env) return env;
  return dataFilePath(RGBD_DEFAULT_MODEL);
}

DetectionMethod parseMethod(const std::string& name) {
  for (DetectionMethod m : allMethods())
    if (methodName(m) == name) return m;
  if (name == methodName(DetectionMethod::kWhitenedHog)) return DetectionMethod::kWhitenedHog;
  throw std::invalid_argument("unknown detection method '" + name +
                              "' (use image-only, multi-scale, single-scale, target-scaling, whitened-hog)");
}

float sizePriorWeight(double radius_m, double mean_m, double sd_m) {
  const double d = (radius_m - mean_m) / sd_m;
  return static_cast<float>(std::exp(-0.5 * d * d));
}

double iou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  const double uni = static_cast<double>(a.area()) + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::vector<Detection> nonMaximumSuppression(std::vector<Detection> hyp, double iou_threshold, int max_keep) {
  std::vector<size_t> order(hyp.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return hyp[a].score > hyp[b].score; });
  std::vector<Detection> kept;
  for (size_t i : order) {
    if (max_keep >= 0 && static_cast<int>(kept.size()) >= max_keep) break;
    bool suppressed = false;
    for (const Detection& k : kept)
      if (iou(k.box, hyp[i].box) > iou_threshold) {
        suppressed = true;
        break;
      }
    if (!suppressed) kept.push_back(hyp[i]);
  }
  return kept;
}

int bestOf(const DetectionList& list, DetectionMethod method) {
  int best = -1;
  for (size_t i = 0; i < list.detections.size(); ++i)
    if (list.detections[i].method == method && (best < 0 || list.detections[i].score > list.detections[best].score))
      best = static_cast<int>(i);
  return best;
}

HogDetector::HogDetector(DetectorParams params) : params_(std::move(params)), extractor_(params_.hog) {
  if (params_.methods.empty()) throw std::invalid_argument("detector: no detection method selected");
  if (!(params_.min_scale > 0) || params_.max_scale < params_.min_scale || !(params_.scale_step > 0))
    throw std::invalid_argument("detector: scales must satisfy 0 < min_scale <= max_scale and scale_step > 0");
  if (params_.size_prior && !(params_.size_prior_sd_m > 0))
    throw std::invalid_argument("detector: size prior standard deviation must be > 0");
  if (params_.prototype_max_side < 0) throw std::invalid_argument("detector: prototype_max_side must be >= 0");
  const int n = static_cast<int>(std::floor((params_.max_scale - params_.min_scale) / params_.scale_step + 1e-6)) + 1;
  for (int i = 0; i < n; ++i) scales_.push_back(params_.min_scale + i * params_.scale_step);
  if (std::find(params_.methods.begin(), params_.methods.end(), DetectionMethod::kWhitenedHog) !=
      params_.methods.end())
    setModel(whitened::Model::load(params_.whitened_model.empty() ? defaultModelPath() : params_.whitened_model));
}

void HogDetector::setModel(const whitened::Model& model) {
  const int terms = params_.whitened_terms == whitened::kAutoTerms ? model.default_terms : params_.whitened_terms;
  scorer_ = std::make_unique<whitened::Scorer>(model, terms, params_.whitened_min_side_px);
}

double HogDetector::whitenedThreshold() const {
  if (params_.whitened_threshold >= 0) return params_.whitened_threshold;
  return scorer_ ? scorer_->combiner().threshold : 0.5;
}

std::vector<Detection> HogDetector::whitenedHypotheses(const cv::Mat& color, const Segmentation& segmentation,
                                                       const NetworkEvidence* evidence) {
  if (!scorer_) throw std::logic_error("detector: whitened-hog needs a model (setModel)");
  std::vector<Detection> out;
  // A threshold given overrides the learned ones (one per combiner: with and without the network).
  const bool given = params_.whitened_threshold >= 0;
  const double given_logit = whitened::logitOf(params_.whitened_threshold);
  std::map<int, const Segment*> by_id;
  for (const Segment& s : segmentation.segments) by_id[s.id] = &s;
  if (evidence && scorer_->scores(*evidence)) ++stats_.frames_with_evidence;
  for (const whitened::SegmentScore& s : scorer_->score(color, segmentation, evidence)) {
    ++stats_.hypotheses;
    if (s.logit < (given ? given_logit : s.threshold_logit)) continue;  // a frame may have no detection
    Detection d;
    d.segment_id = s.segment_id;
    d.method = DetectionMethod::kWhitenedHog;
    d.score = s.probability;
    d.raw_score = s.hog;
    d.weight = 1.0f;
    d.template_index = s.template_index;
    d.template_scale = s.box_scale;
    d.box = s.box & cv::Rect(0, 0, color.cols, color.rows);
    if (d.box.empty()) d.box = by_id.at(s.segment_id)->bbox;
    d.centroid = by_id.at(s.segment_id)->centroid;
    out.push_back(d);
  }
  return out;
}

HogDetector::ScaledPrototype HogDetector::prepare(const Prototype& p, double scale) const {
  ScaledPrototype sp;
  sp.scale = scale;
  const auto snap = [](double v) { return static_cast<int>(std::lround(v / kCellSize)) * kCellSize; };
  sp.size = cv::Size(snap(p.image.cols * scale), snap(p.image.rows * scale));
  if (sp.size.width < hog::kBlockSize || sp.size.height < hog::kBlockSize) return sp;  // unusable
  cv::Mat image, mask;
  const bool shrink = sp.size.width < p.image.cols;
  cv::resize(p.image, image, sp.size, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  if (!p.mask.empty()) cv::resize(p.mask, mask, sp.size, 0, 0, cv::INTER_NEAREST);
  sp.grid = extractor_.compute(image, mask);
  sp.sum = sp.grid.sum(0, 0, sp.grid.cols(), sp.grid.rows());
  sp.usable = !sp.grid.empty() && sp.sum > 0;
  return sp;
}

void HogDetector::setPrototypes(const std::vector<Prototype>& prototypes) {
  if (prototypes.empty()) throw std::runtime_error("detector: no prototype given");
  std::vector<PreparedPrototype> prepared;
  for (const Prototype& p : prototypes) {
    const std::string problem = prototypeProblem(p);
    if (!problem.empty()) throw std::runtime_error(problem);
    PreparedPrototype pp;
    pp.source = p;
    const int side = std::max(p.image.cols, p.image.rows);
    if (params_.prototype_max_side > 0 && side != params_.prototype_max_side) {
      const double f = static_cast<double>(params_.prototype_max_side) / side;
      const cv::Size size(std::max(1, static_cast<int>(std::lround(p.image.cols * f))),
                          std::max(1, static_cast<int>(std::lround(p.image.rows * f))));
      cv::resize(p.image, pp.source.image, size, 0, 0, f < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
      if (!p.mask.empty()) cv::resize(p.mask, pp.source.mask, size, 0, 0, cv::INTER_NEAREST);
    }
    pp.unit = prepare(pp.source, 1.0);
    if (!pp.unit.usable)
      throw std::runtime_error("prototype '" + p.name + "' has no gradients (or is smaller than one HOG block) at scale 1");
    for (double s : scales_) pp.scaled.push_back(prepare(pp.source, s));
    prepared.push_back(std::move(pp));
  }
  prototypes_ = std::move(prepared);
}

float HogDetector::windowScore(const hog::BlockGrid& grid, const ScaledPrototype& sp, int cx, int cy) {
  const int cols = grid.cellCols() - (sp.grid.cols() + 1) + 1, rows = grid.cellRows() - (sp.grid.rows() + 1) + 1;
  std::vector<float>& map = score_cache_[&sp];
  if (map.empty()) map.assign(static_cast<size_t>(cols) * rows, std::numeric_limits<float>::quiet_NaN());
  float& s = map[static_cast<size_t>(cy) * cols + cx];
  if (std::isnan(s)) s = hog::windowIntersection(grid, cx, cy, sp.grid, sp.sum);
  return s;
}

HogDetector::Slid HogDetector::slide(const hog::BlockGrid& grid, const cv::Rect& region, const ScaledPrototype& sp,
                                     Detection& best) {
  const int wc = sp.grid.cols() + 1, hc = sp.grid.rows() + 1;  // window in cells
  const int max_cx = grid.cellCols() - wc, max_cy = grid.cellRows() - hc;
  if (grid.empty() || max_cx < 0 || max_cy < 0) return Slid::kTooLarge;
  if (params_.small_segment == SmallSegment::kSkip &&
      (region.width < wc * kCellSize || region.height < hc * kCellSize))
    return Slid::kDoesNotFit;
  // Start cells of the windows inside the region; a region narrower than the
  // window gets one window centred on it.
  auto range = [](int start, int length, int window_cells, int max_start, int& lo, int& hi) {
    lo = (start + kCellSize - 1) / kCellSize;
    hi = (start + length - window_cells * kCellSize) / kCellSize;
    if (start + length - window_cells * kCellSize < 0 || lo > hi) {
      const double centre = start + length * 0.5 - window_cells * kCellSize * 0.5;
      lo = hi = std::clamp(static_cast<int>(std::lround(centre / kCellSize)), 0, max_start);
    }
    hi = std::min(hi, max_start);
    lo = std::min(lo, hi);
  };
  int x0, x1, y0, y1;
  range(region.x, region.width, wc, max_cx, x0, x1);
  range(region.y, region.height, hc, max_cy, y0, y1);
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx) {
      const float s = windowScore(grid, sp, cx, cy);
      if (s > best.raw_score) {
        best.raw_score = s;
        best.template_scale = static_cast<float>(sp.scale);
        best.box = cv::Rect(cx * kCellSize, cy * kCellSize, wc * kCellSize, hc * kCellSize);
      }
    }
  return Slid::kScored;
}

void HogDetector::slideAll(const hog::BlockGrid& grid, const ScaledPrototype& sp, int prototype,
                           std::vector<Detection>& out) {
  const int wc = sp.grid.cols() + 1, hc = sp.grid.rows() + 1;
  const int max_cx = grid.cellCols() - wc, max_cy = grid.cellRows() - hc;
  for (int cy = 0; cy <= max_cy; ++cy)
    for (int cx = 0; cx <= max_cx; ++cx) {
      Detection d;
      d.method = DetectionMethod::kImageOnly;
      d.raw_score = windowScore(grid, sp, cx, cy);
      d.score = d.raw_score;
      d.weight = 1.0f;
      d.template_index = prototype;
      d.template_scale = static_cast<float>(sp.scale);
      d.box = cv::Rect(cx * kCellSize, cy * kCellSize, wc * kCellSize, hc * kCellSize);
      out.push_back(d);
    }
}

std::vector<Detection> HogDetector::hypothesesImpl(DetectionMethod method, const cv::Mat& color,
                                                   const hog::BlockGrid& grid, const Segmentation& segmentation,
                                                   const NetworkEvidence* evidence) {
  if (method == DetectionMethod::kWhitenedHog) return whitenedHypotheses(color, segmentation, evidence);
  std::vector<Detection> out;
  if (method == DetectionMethod::kImageOnly) {
    for (size_t p = 0; p < prototypes_.size(); ++p)
      for (const ScaledPrototype& sp : prototypes_[p].scaled) {
        if (!sp.usable) continue;
        if (sp.size.width > color.cols || sp.size.height > color.rows) {
          ++stats_.windows_too_large;
          continue;
        }
        slideAll(grid, sp, static_cast<int>(p), out);
      }
    stats_.hypotheses += static_cast<int64_t>(out.size());
    return out;
  }
  const cv::Rect frame_rect(0, 0, color.cols, color.rows);
  for (const Segment& seg : segmentation.segments) {
    const cv::Rect box = seg.bbox & frame_rect;
    if (box.empty()) {
      ++stats_.segments_outside;
      continue;
    }
    if (std::min(box.width, box.height) < params_.min_segment_side_px) {
      ++stats_.segments_too_small;
      continue;
    }
    Detection best;
    best.segment_id = seg.id;
    best.method = method;
    best.raw_score = -1.0f;
    best.centroid = seg.centroid;
    bool any = false;
    for (size_t p = 0; p < prototypes_.size(); ++p) {
      const PreparedPrototype& pp = prototypes_[p];
      const float before = best.raw_score;
      if (method == DetectionMethod::kTargetScaling) {
        // The largest centred part of the box with the prototype's aspect, resized to it.
        const cv::Size target = pp.unit.size;
        const double f = std::max(static_cast<double>(target.width) / box.width,
                                  static_cast<double>(target.height) / box.height);
        const int cw = std::clamp(static_cast<int>(std::lround(target.width / f)), 1, box.width);
        const int ch = std::clamp(static_cast<int>(std::lround(target.height / f)), 1, box.height);
        const cv::Rect crop(box.x + (box.width - cw) / 2, box.y + (box.height - ch) / 2, cw, ch);
        cv::Mat scaled;
        cv::resize(color(crop), scaled, target, 0, 0, f < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
        const hog::BlockGrid g = extractor_.compute(scaled);
        const float s = hog::windowIntersection(g, 0, 0, pp.unit.grid, pp.unit.sum);
        any = true;
        if (s > best.raw_score) {
          best.raw_score = s;
          best.template_scale = 1.0f;
          best.box = crop;
        }
      } else {
        auto note = [&](Slid r) {
          if (r == Slid::kScored) any = true;
          else if (r == Slid::kTooLarge) ++stats_.windows_too_large;
          else ++stats_.windows_not_fitting;
        };
        if (method == DetectionMethod::kSingleScale) {
          note(slide(grid, box, pp.unit, best));
        } else {
          for (const ScaledPrototype& sp : pp.scaled)
            if (sp.usable) note(slide(grid, box, sp, best));
        }
      }
      if (best.raw_score > before) best.template_index = static_cast<int>(p);
    }
    if (!any) continue;
    best.weight = params_.size_prior
                           ? sizePriorWeight(seg.radius, params_.size_prior_mean_m, params_.size_prior_sd_m)
                           : 1.0f;
    best.score = best.raw_score * best.weight;
    out.push_back(best);
    ++stats_.hypotheses;
  }
  return out;
}

DetectionList HogDetector::detect(const cv::Mat& color, const Segmentation& segmentation,
                                  const NetworkEvidence* evidence) {
  const bool report_method = std::any_of(params_.methods.begin(), params_.methods.end(),
                                         [](DetectionMethod m) { return m != DetectionMethod::kWhitenedHog; });
  if (report_method && prototypes_.empty()) throw std::logic_error("detector: setPrototypes() before detect()");
  if (color.empty() || color.depth() != CV_8U || (color.channels() != 3 && color.channels() != 1))
    throw std::invalid_argument("detector: the frame's colour image must be 8-bit, 1 or 3 channels");
  ++stats_.frames;
  DetectionList list;
  list.utime = segmentation.utime;
  list.seq = segmentation.seq;
  const bool sliding = std::any_of(params_.methods.begin(), params_.methods.end(),
                                   [](DetectionMethod m) {
                                     return m == DetectionMethod::kImageOnly || m == DetectionMethod::kMultiScale ||
                                            m == DetectionMethod::kSingleScale;
                                   });
  // One block grid of the whole frame serves every sliding window of every method.
  const hog::BlockGrid grid = sliding ? extractor_.compute(color) : hog::BlockGrid();
  score_cache_.clear();
  for (DetectionMethod m : params_.methods) {
    std::vector<Detection> kept = nonMaximumSuppression(hypothesesImpl(m, color, grid, segmentation, evidence), params_.nms_iou,
                                                        params_.max_detections_per_method);
    list.detections.insert(list.detections.end(), kept.begin(), kept.end());
  }
  score_cache_.clear();
  list.best = bestOf(list, params_.methods.front());
  return list;
}

DetectionList HogDetector::detect(const RgbdFrame& frame, const Segmentation& segmentation,
                                  const NetworkEvidence* evidence) {
  DetectionList list = detect(frame.color, segmentation, evidence);
  list.utime = frame.utime;
  list.seq = frame.seq;
  return list;
}

}  // namespace rgbd
