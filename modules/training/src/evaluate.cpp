#include "rgbd/training/evaluate.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "rgbd/detection_metrics.hpp"
#include "rgbd/dnn_detector/options.hpp"
#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/whitened.hpp"
#include "rgbd/sequence_folder.hpp"

namespace rgbd::training {

namespace w = rgbd::whitened;

EvaluationTotals evaluateModel(const std::string& model_path, const std::vector<std::string>& dirs,
                               const FrameSegmenterParams& segmenter_params, const EvaluationOptions& options) {
  if (dirs.empty()) throw std::invalid_argument("evaluation needs sequence folders");
  const std::string& terms = options.terms;
  const bool per_frame = options.per_frame;
  rgbd::DetectorParams params;
  params.methods = {rgbd::DetectionMethod::kWhitenedHog};
  params.whitened_model = model_path;
  params.whitened_terms = terms == "auto" ? w::kAutoTerms : w::parseTerms(terms);
  params.whitened_threshold = options.threshold;
  params.whitened_min_side_px = options.min_side_px;
  rgbd::HogDetector detector(params);
  rgbd::FrameSegmenter segmenter(segmenter_params);
  std::unique_ptr<rgbd::dnn::EvidenceExtractor> evidence;
  if ((detector.scorer()->terms() & w::kNetworkTerms) && options.network != "off") {
    rgbd::dnn::EvidenceParams p = rgbd::loadEvidenceParams(options.dnn_config);
    if (!options.network.empty()) p.network = options.network;
    evidence = std::make_unique<rgbd::dnn::EvidenceExtractor>(p);
  }
  EvaluationTotals all;
  std::cout << "| sequence | labelled frames | found | frames without a bag | false positives there | false "
               "positives, all frames |\n|---|---|---|---|---|---|\n";
  for (const std::string& dir : dirs) {
    const rgbd::SequenceFolder seq = rgbd::SequenceFolder::open(dir);
    int labelled = 0, correct = 0, bagless = 0, fp_bagless = 0, fp = 0;
    for (size_t i = 0; i < seq.size(); ++i) {
      rgbd::RgbdFrame frame = seq.load(i);
      frame.seq = static_cast<int64_t>(i);
      const rgbd::Segmentation seg = segmenter.compute(frame);
      const auto n0 = std::clock();
      std::optional<rgbd::NetworkEvidence> net;
      if (evidence) net = evidence->compute(frame.color, seg);
      const auto c0 = std::clock();
      all.network_ms += 1000.0 * static_cast<double>(c0 - n0) / CLOCKS_PER_SEC;
      const rgbd::DetectionList list = detector.detect(frame, seg, net ? &*net : nullptr);
      all.cpu_ms += 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      std::vector<cv::Rect> labels;
      for (const auto& l : seq.labels(i)) labels.push_back(l.box);
      labels.empty() ? ++bagless : ++labelled;
      for (const rgbd::Detection& d : list.detections)
        if (!rgbd::centreInside(d.box, labels)) ++fp;  // every reported hypothesis outside the labels
      if (per_frame) {
        // The best hypothesis, and the best one on the bag: how far the threshold is from each.
        const rgbd::Detection* on_bag = nullptr;
        for (const rgbd::Detection& d : list.detections)
          if (rgbd::centreInside(d.box, labels) && (!on_bag || d.score > on_bag->score)) on_bag = &d;
        std::printf("  %s frame %zu: best ", seq.name().c_str(), i);
        if (list.best < 0) {
          std::printf("none");
        } else {
          const rgbd::Detection& b = list.detections[list.best];
          std::printf("p %.3f z %.1f at %d,%d %dx%d%s", b.score, b.raw_score, b.box.x, b.box.y, b.box.width,
                      b.box.height, rgbd::centreInside(b.box, labels) ? " (bag)" : "");
        }
        if (on_bag) std::printf("; on the bag p %.3f z %.1f", on_bag->score, on_bag->raw_score);
        std::vector<float> zs;
        for (const rgbd::Detection& d : list.detections) zs.push_back(d.raw_score);
        std::sort(zs.rbegin(), zs.rend());
        if (zs.size() > 1) std::printf("; z 2nd %.1f, median %.1f of %zu", zs[1], zs[zs.size() / 2], zs.size());
        std::printf("\n");
      }
      // Table 1's outcome of the frame (detection_metrics.hpp), as rgbd-eval scores it.
      std::optional<cv::Rect> best;
      if (list.best >= 0) best = list.detections[static_cast<size_t>(list.best)].box;
      const rgbd::FrameOutcome outcome = rgbd::classifyFrame(best, labels);
      if (outcome == rgbd::FrameOutcome::kFound) ++correct;
      if (labels.empty() && outcome == rgbd::FrameOutcome::kFalsePositive) ++fp_bagless;
    }
    std::printf("| %s | %d | %.2f | %d | %.2f | %.2f |\n", seq.name().c_str(), labelled,
                labelled ? static_cast<double>(correct) / labelled : 0.0, bagless,
                bagless ? static_cast<double>(fp_bagless) / bagless : 0.0,
                seq.size() ? static_cast<double>(fp) / seq.size() : 0.0);
    all.labelled += labelled;
    all.found += correct;
    all.bagless += bagless;
    all.fp_bagless += fp_bagless;
    all.fp += fp;
    all.frames += static_cast<int>(seq.size());
  }
  all.threshold = detector.whitenedThreshold();
  std::printf("| all | %d | %.3f | %d | %.3f | %.3f |\n", all.labelled, all.foundFraction(), all.bagless,
              all.falsePositivesPerEmptyFrame(), all.frames ? static_cast<double>(all.fp) / all.frames : 0.0);
  std::printf("whitened-hog (%s, threshold %.3f): %.2f ms CPU per frame (detection only, %d frames)",
              w::termsName(detector.scorer()->terms()).c_str(), all.threshold, all.frames ? all.cpu_ms / all.frames : 0.0,
              all.frames);
  if (evidence) std::printf("; the network's evidence %.2f ms CPU per frame", all.network_ms / std::max(1, all.frames));
  std::printf("\n");
  std::fflush(stdout);
  return all;
}

}  // namespace rgbd::training

