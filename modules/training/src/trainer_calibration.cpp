// Trainer's second and third passes: the calibration frames' segments scored by the HOG term
// alone, then the shape and colour terms fitted on them and one combiner and threshold per
// subset of terms. The first pass and the templates are in trainer.cpp.
#include "rgbd/training/trainer.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "rgbd/detection_metrics.hpp"

namespace rgbd::training {

namespace w = rgbd::whitened;

std::vector<double> colourLogRatio(const std::vector<double>& bag_counts, const std::vector<double>& other_counts) {
  std::vector<double> hp(bag_counts.size()), hn(other_counts.size());
  for (size_t b = 0; b < hp.size(); ++b) hp[b] = bag_counts[b] + 1.0, hn[b] = other_counts[b] + 1.0;
  const double sp = std::accumulate(hp.begin(), hp.end(), 0.0), sn = std::accumulate(hn.begin(), hn.end(), 0.0);
  std::vector<double> llr(hp.size());
  for (size_t b = 0; b < hp.size(); ++b) llr[b] = std::log((hp[b] / sp) / (hn[b] / sn));
  return llr;
}

void Trainer::addCalibrationFrame(const cv::Mat& color, const Segmentation& seg, const std::vector<cv::Rect>& labels,
                                  bool real, const std::string& scene, const std::string& photo,
                                  const NetworkEvidence* evidence) {
  if (!templates_built_) throw std::logic_error("addCalibrationFrame() before buildTemplates()");
  const int fi = static_cast<int>(frames_.size());
  int group = static_cast<int>(std::find(scenes_.begin(), scenes_.end(), scene) - scenes_.begin());
  if (scene.empty() || group == static_cast<int>(scenes_.size())) {
    group = static_cast<int>(scenes_.size());
    scenes_.push_back(scene.empty() ? "#" + std::to_string(fi) : scene);
  }
  if (evidence && evidence->features != options_.network_features)
    throw std::invalid_argument("calibration evidence made as '" + evidence->features + "', the trainer expects '" +
                                options_.network_features + "'");
  frames_.push_back({!labels.empty(), real, group});
  frames_.back().evidence = evidence != nullptr;
  frames_.back().photo = photo;
  counts_.calib_evidence_frames += evidence != nullptr;
  const auto hists = w::Scorer::colourHistograms(color, seg);
  // Cross-fitting: an object from a known photo is scored without that photo's positives.
  const w::Scorer* scorer = hog_only_.get();
  if (const auto it = photo_fold_.find(photo); it != photo_fold_.end()) {  // ("" is never a fold's photo)
    frames_.back().photo_fold = it->second;
    scorer = fold_hog_only_[static_cast<size_t>(it->second)].get();
    ++counts_.calib_cross_fitted;
  }
  for (const w::SegmentScore& s : scorer->score(color, seg)) {
    size_t k = 0;
    while (seg.segments[k].id != s.segment_id) ++k;
    const Segment& sg = seg.segments[k];
    SegmentSample smp;
    smp.frame = fi;
    smp.hog = s.hog;
    smp.box = s.box;
    smp.window_in_label = centreInside(s.box, labels);
    double best_iou = 0;
    for (const cv::Rect& l : labels) best_iou = std::max(best_iou, boxIou(sg.bbox, l));
    smp.positive = centreInside(sg.bbox, labels) && best_iou >= 0.3;
    smp.negative = isNegative(sg.bbox, labels);
    smp.shape_features = w::shapeFeatures(sg);
    smp.hist = hists[k];
    smp.segment = w::describe(s, sg);
    if (const SegmentEvidence* e = evidence ? evidence->find(sg.id) : nullptr) {
      smp.has_evidence = true;
      smp.net = {0, w::NetworkTerm::scoreLogit(e->backpack), w::NetworkTerm::scoreLogit(e->handbag),
                 w::NetworkTerm::scoreLogit(e->suitcase)};
      smp.embedding = e->embedding;
      ++counts_.evidence_segments;
    }
    samples_.push_back(std::move(smp));
  }
}

void Trainer::addColourExamples(const cv::Mat& color, const cv::Mat& mask, const std::string& photo) {
  cv::Mat lab;
  cv::cvtColor(color, lab, cv::COLOR_RGB2Lab);
  std::vector<double>& bins = photo_colour_of_[photo];
  bins.resize(w::kColourBins, 0.0);
  for (int y = 0; y < lab.rows; ++y)
    for (int x = 0; x < lab.cols; ++x)
      if (mask.at<uint8_t>(y, x)) {
        bins[w::colourBin(lab.at<cv::Vec3b>(y, x))] += 1.0;
        ++counts_.photo_colour_pixels;
      }
}

void Trainer::writeSamples(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("'" + path + "': cannot write");
  std::fprintf(f, "frame,real,labelled,positive,negative,in_label,hog,margin,e0,e1,e2,h,x,y,w,h_px,points,depth,radius,L,A,B,hist\n");
  for (const auto& s : samples_) {
    std::fprintf(f, "%d,%d,%d,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%d,%d,%d,%.4f,%.4f,%.2f,%.2f,%.2f,", s.frame,
                 frames_[s.frame].real ? 1 : 0, frames_[s.frame].labelled ? 1 : 0, s.positive, s.negative,
                 s.window_in_label, s.hog, s.margin, s.shape_features[0], s.shape_features[1], s.shape_features[2],
                 s.shape_features[3], s.box.x, s.box.y, s.box.width, s.box.height, s.segment.points, s.segment.depth_m,
                 s.segment.radius_m, s.segment.lab[0], s.segment.lab[1], s.segment.lab[2]);
    for (int b = 0; b < w::kColourBins; ++b) std::fprintf(f, b ? " %d" : "%d", s.hist[b]);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

void Trainer::fitTerms() {
  // A sample counts as a bag for the ratios left without photo fold `left_out` (-1: none left out).
  auto bagFor = [&](const SegmentSample& s, int left_out) {
    return s.positive && (left_out < 0 || frames_[s.frame].photo_fold != left_out);
  };
  // Shape: Gaussian ratios per feature.
  auto shapeRatios = [&](int left_out) {
    std::vector<w::GaussianRatio> ratios;
    for (int k = 0; k < 4; ++k) {
      std::vector<double> p, n;
      for (const auto& s : samples_) {
        if (bagFor(s, left_out)) p.push_back(s.shape_features[k]);
        if (s.negative) n.push_back(s.shape_features[k]);
      }
      ratios.push_back(fitRatio(w::kShapeFeatureNames[k], p, n));
    }
    return ratios;
  };
  // Colour: bin frequencies of bag and other segment pixels, and of the photos' object pixels.
  auto colourRatio = [&](int left_out) {
    std::vector<double> hp(w::kColourBins, 0.0), hn(w::kColourBins, 0.0), photo(w::kColourBins, 0.0);
    for (const auto& s : samples_)
      for (int b = 0; b < w::kColourBins; ++b) {
        if (bagFor(s, left_out)) hp[b] += s.hist[b];
        if (s.negative) hn[b] += s.hist[b];
      }
    for (const auto& [name, bins] : photo_colour_of_) {
      const auto it = photo_fold_.find(name);
      if (left_out >= 0 && it != photo_fold_.end() && it->second == left_out) continue;
      for (int b = 0; b < w::kColourBins; ++b) photo[b] += bins[b];  // (whole pixel counts: exact)
    }
    for (int b = 0; b < w::kColourBins; ++b) hp[b] += options_.photo_colour_weight * photo[b];
    return colourLogRatio(hp, hn);
  };
  model_.shape = shapeRatios(-1);
  model_.colour_llr = colourRatio(-1);
  // Cross-fitting: the frames of photo fold f take the ratios fitted without that fold.
  std::vector<std::vector<w::GaussianRatio>> fold_shape;
  std::vector<std::vector<double>> fold_llr;
  for (int f = 0; f < options_.photo_folds; ++f) {
    fold_shape.push_back(shapeRatios(f));
    fold_llr.push_back(colourRatio(f));
  }
  for (auto& s : samples_) {
    const int fold = frames_[s.frame].photo_fold;
    const std::vector<w::GaussianRatio>& shape = fold >= 0 ? fold_shape[static_cast<size_t>(fold)] : model_.shape;
    s.shape = 0;
    for (int k = 0; k < 4; ++k) s.shape += shape[k](s.shape_features[k]);
    const std::vector<double>& llr = fold >= 0 ? fold_llr[static_cast<size_t>(fold)] : model_.colour_llr;
    double sum = 0;
    int n = 0;
    for (int b = 0; b < w::kColourBins; ++b) {
      sum += s.hist[b] * llr[b];
      n += s.hist[b];
    }
    s.colour = n > 0 ? sum / n : 0;
  }
  // The frame context of each segment (Combiner::margin_weight): its z against its frame's others.
  setFrameMargins(samples_);
}

w::Combiner Trainer::fitCombiner(int terms, nlohmann::json& subsets) const {
  if (options_.combiner == "forest") {
    w::Combiner cb;
    cb.terms = terms;
    ForestFit fit = fitForest(terms, samples_, frames_, options_.forest);
    cb.forest = std::move(fit.forest);
    return withThreshold(cb, chooseThreshold(fit.held_out, samples_, frames_, options_.objective), subsets);
  }
  std::vector<int> cols;
  for (int k = 0; k < 3; ++k)
    if (terms & (1 << k)) cols.push_back(k);
  std::vector<const SegmentSample*> train;
  for (const auto& s : samples_)
    if (s.positive || s.negative) train.push_back(&s);
  Eigen::MatrixXd x(train.size(), cols.size());
  Eigen::VectorXd y(train.size());
  for (size_t i = 0; i < train.size(); ++i) {
    const double v[3] = {train[i]->hog, train[i]->shape, train[i]->colour};
    for (size_t c = 0; c < cols.size(); ++c) x(i, c) = v[cols[c]];
    y[i] = train[i]->positive ? 1 : 0;
  }
  Eigen::VectorXd beta;
  fitLogistic(x, y, beta);
  w::Combiner cb;
  cb.terms = terms;
  cb.bias = beta[0];
  for (size_t c = 0; c < cols.size(); ++c) cb.weights[cols[c]] = beta[c + 1];
  ThresholdChoice best = chooseThreshold(cb, samples_, frames_, options_.objective);
  if (terms & w::kHogTerm) {
    // The fit above sees segments one at a time; Table 1 scores each frame's best segment
    // against every other segment of the frame and against rooms without a bag. So the
    // direction of the combination (shape, colour and margin per unit of z) is chosen on the
    // frames instead, by the threshold objective, smoothed over neighbouring grid points so
    // that a lucky single point does not win; then its scale and bias are refitted on the
    // segments, so that p stays a segment probability.
    const std::vector<double> ws = (terms & w::kShapeTerm) ? grid(0, options_.direction_shape_max, options_.direction_shape_max / 12) : std::vector<double>{0};
    const std::vector<double> wc = (terms & w::kColourTerm) ? grid(0, options_.direction_colour_max, options_.direction_colour_max / 12) : std::vector<double>{0};
    const std::vector<double> wm =
        options_.margin_weight >= 0 ? std::vector<double>{options_.margin_weight} : grid(0, 2, 0.25);
    const Direction d = chooseDirection(ws, wc, wm, samples_, frames_, options_.objective);
    Eigen::MatrixXd xs(train.size(), 1);
    for (size_t i = 0; i < train.size(); ++i)
      xs(i, 0) = train[i]->hog + d.shape * train[i]->shape + d.colour * train[i]->colour + d.margin * train[i]->margin;
    Eigen::VectorXd ab;
    fitLogistic(xs, y, ab);
    if (ab[1] > 0) {
      cb.bias = ab[0];
      cb.weights = {ab[1], ab[1] * d.shape, ab[1] * d.colour};
      cb.margin_weight = ab[1] * d.margin;
      best = chooseThreshold(cb, samples_, frames_, options_.objective);
      spdlog::info("terms {}: direction per unit of z: shape {:.2f} colour {:.2f} margin {:.2f} (objective {:.1f}, "
                   "smoothed {:.2f})",
                   w::termsName(terms), d.shape, d.colour, d.margin, d.objective, d.smoothed);
    }
  }
  return withThreshold(cb, best, subsets);
}

w::Combiner Trainer::withThreshold(w::Combiner cb, const ThresholdChoice& best, nlohmann::json& subsets) const {
  const int labelled = counts_.calib_frames - counts_.calib_bagless;
  cb.threshold = best.threshold;
  cb.train_recall = labelled > 0 ? static_cast<double>(best.correct) / labelled : 0;
  cb.train_fp_per_frame = counts_.calib_bagless > 0 ? static_cast<double>(best.fp_bagless) / counts_.calib_bagless : 0;
  subsets.push_back({{"terms", w::termsName(cb.terms)}, {"correct_frames", best.correct}, {"false_positives", best.fp},
                     {"false_positives_bagless", best.fp_bagless}});
  const std::string how = !cb.forest.empty() ? std::string("forest (held out by scene)")
                          : fmt::format("weights hog {:.3f} shape {:.3f} colour {:.3f} margin {:.2f} bias {:.3f}",
                                        cb.weights[0], cb.weights[1], cb.weights[2], cb.margin_weight, cb.bias);
  spdlog::info("terms {}: {}; threshold {:.3f}: {}/{} frames correct, {} false positives ({} in {} frames without a bag)",
               w::termsName(cb.terms), how, cb.threshold, best.correct, labelled, best.fp, best.fp_bagless,
               counts_.calib_bagless);
  return cb;
}

void Trainer::fitCombiners(nlohmann::json& subsets) {
  model_.combiners.clear();
  for (int terms = 1; terms <= w::kAllTerms; ++terms) model_.combiners.push_back(fitCombiner(terms, subsets));
}

w::Model Trainer::finish(nlohmann::json record) {
  if (!templates_built_) throw std::logic_error("finish() before buildTemplates()");
  counts_.calib_frames = static_cast<int>(frames_.size());
  counts_.calib_bagless = counts_.calib_real_frames = counts_.calib_real_bagless = 0;
  for (const FrameInfo& f : frames_) {
    counts_.calib_bagless += !f.labelled;
    counts_.calib_real_frames += f.real;
    counts_.calib_real_bagless += f.real && !f.labelled;
  }
  counts_.bag_segments = counts_.other_segments = 0;
  for (const auto& s : samples_) counts_.bag_segments += s.positive, counts_.other_segments += s.negative;
  spdlog::info("calibration: {} frames ({} without a bag; {} real, {} of them without a bag), {} segments: {} bag, "
               "{} other",
               counts_.calib_frames, counts_.calib_bagless, counts_.calib_real_frames, counts_.calib_real_bagless,
               samples_.size(), counts_.bag_segments, counts_.other_segments);
  if (counts_.bag_segments < 5 || counts_.other_segments < 5)
    throw std::runtime_error("too few bag or other segments to calibrate on");
  fitTerms();
  nlohmann::json subsets = nlohmann::json::array();
  fitCombiners(subsets);
  fitNetworkTerm(subsets);
  record["background_frames"] = counts_.background_frames;
  record["positives"] = counts_.generated_positives;
  record["calib_frames"] = counts_.calib_frames;
  record["calib_frames_without_bag"] = counts_.calib_bagless;
  record["calib_bag_segments"] = counts_.bag_segments;
  record["calib_other_segments"] = counts_.other_segments;
  record["subsets"] = subsets;
  if (!model_.network.empty()) {
    record["network_features"] = options_.network_features;
    record["network_ridge"] = options_.network_ridge;
    record["network_folds"] = options_.network_folds;
    record["calib_evidence_frames"] = counts_.calib_evidence_frames;
    record["evidence_segments"] = counts_.evidence_segments;
  }
  if (options_.photo_folds > 0) {
    record["photo_folds"] = options_.photo_folds;
    record["calib_cross_fitted_frames"] = counts_.calib_cross_fitted;
    spdlog::info("cross-fitting: {} calibration frames scored without their photo", counts_.calib_cross_fitted);
  }
  if (counts_.real_positives > 0 || counts_.calib_real_frames > 0 || counts_.photo_colour_pixels > 0) {
    record["real_positives"] = counts_.real_positives;
    record["real_clusters"] = options_.real_clusters;
    record["calib_real_frames"] = counts_.calib_real_frames;
    record["calib_real_frames_without_bag"] = counts_.calib_real_bagless;
    record["real_frame_weight"] = options_.objective.real_weight;
    record["photo_colour_pixels"] = counts_.photo_colour_pixels;
    record["photo_colour_weight"] = options_.photo_colour_weight;
  }
  model_.training = std::move(record);
  return model_;
}

}  // namespace rgbd::training
