// rgbd-train-detector: learns the whitened-hog model (include/rgbd/hog_detector/whitened.hpp)
// from the project's own generated scenes (rgbd_synth, in process) and optional photos:
//  1. template frames (--template-seeds): background mean and stationary autocovariance of HOG
//     blocks over the whole frames (unlabelled use: every pixel, bag or not), and the labelled
//     bag boxes as positives, clustered (k-means) into --clusters templates; photos
//     (--prototype) add one template each;
//  2. calibration frames (--calib-seeds): the segmenter's segments of each frame, labelled
//     by the ground-truth boxes, fit the shape and colour terms, a logistic combiner per
//     subset of terms, and its threshold on each frame's best hypothesis.
// Deterministic: the same options give the same file.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/prototype.hpp"
#include "rgbd/hog_detector/whitened.hpp"
#include "rgbd/segmenter/frame_segmenter.hpp"
#include "rgbd/sequence_folder.hpp"
#include "rgbd/synth/generator.hpp"

namespace w = rgbd::whitened;

namespace {

constexpr double kNoScore = 1e300;  // a logit beyond any frame's

struct SegmentSample {
  int frame = 0;
  bool positive = false, negative = false;  // for the terms; neither = ambiguous (partly a bag)
  bool window_in_label = false;             // the Table 1 criterion for the hypothesis window
  cv::Rect box;                             // the window
  double hog = 0, shape = 0, colour = 0, margin = 0;
  std::array<double, 4> shape_features{};
  std::vector<int> hist;
};

struct FrameInfo {
  bool labelled = false;
};

/// A threshold on the frames' best hypotheses and what it gives on the calibration frames.
struct ThresholdChoice {
  double objective = -1e18;
  double threshold = 1.0;  ///< on p
  int correct = 0, fp = 0, fp_bagless = 0;
};

// The threshold for combiner `c` over each frame's best hypothesis (what Table 1 scores),
// compared as logits (p saturates near 1). Objective: with max_fp_rate >= 0 the most correct
// frames within that many false positives per frame without a bag (fewer false positives
// break ties), else correct - fp_weight x false positives. Ties keep the lower threshold.
ThresholdChoice chooseThreshold(const w::Combiner& c, const std::vector<SegmentSample>& samples,
                                const std::vector<FrameInfo>& frames, int bagless, double fp_weight,
                                double max_fp_rate) {
  std::vector<double> best(frames.size(), -kNoScore);
  std::vector<bool> best_ok(frames.size(), false);
  for (const auto& s : samples) {
    const double l = c.logit(s.hog, s.shape, s.colour, s.margin);
    if (l > best[s.frame]) {
      best[s.frame] = l;
      best_ok[s.frame] = s.window_in_label;
    }
  }
  std::vector<double> cand;
  for (double b : best)
    if (b > -kNoScore) cand.push_back(b);
  cand.push_back(kNoScore);  // above every frame: no detection at all
  std::sort(cand.begin(), cand.end());
  ThresholdChoice out;
  for (size_t k = 0; k < cand.size(); ++k) {
    int correct = 0, fp = 0, fp_bagless = 0;
    for (size_t f = 0; f < frames.size(); ++f) {
      if (best[f] < cand[k]) continue;
      if (frames[f].labelled && best_ok[f]) {
        ++correct;
      } else {
        ++fp;
        if (!frames[f].labelled) ++fp_bagless;
      }
    }
    const double j = max_fp_rate >= 0 ? (fp_bagless <= max_fp_rate * bagless ? correct - 1e-3 * fp : -1e9 - fp)
                                      : correct - fp_weight * fp;
    if (j > out.objective) {
      // Halfway (in logits) to the next lower frame score, a margin for unseen frames.
      const double t = k == 0 ? cand[0] - 1.0 : k + 1 == cand.size() ? cand[k - 1] + 1.0 : 0.5 * (cand[k] + cand[k - 1]);
      out.objective = j;
      out.threshold = 1.0 / (1.0 + std::exp(-t));
      out.correct = correct;
      out.fp = fp;
      out.fp_bagless = fp_bagless;
    }
  }
  return out;
}

std::vector<double> grid(double from, double to, double step) {
  std::vector<double> v;
  for (int k = 0; from + k * step <= to + 1e-9; ++k) v.push_back(from + k * step);
  return v;
}

/// A combination z + shape x S + colour x C + margin x m and its frame objective.
struct Direction {
  double shape = 0, colour = 0, margin = 0;
  double objective = -1e18, smoothed = -1e18;
};

// Every grid point's threshold objective (chooseThreshold) on the frames; the winner has the
// best mean objective over its 3x3x3 neighbourhood (ties: the first, smallest weights).
Direction chooseDirection(const std::vector<double>& ws, const std::vector<double>& wc, const std::vector<double>& wm,
                          const std::vector<SegmentSample>& samples, const std::vector<FrameInfo>& frames,
                          int bagless, double fp_weight, double max_fp_rate) {
  const int ns = static_cast<int>(ws.size()), nc = static_cast<int>(wc.size()), nm = static_cast<int>(wm.size());
  std::vector<double> obj(static_cast<size_t>(ns) * nc * nm);
  auto at = [&](int i, int j, int k) -> double& { return obj[(static_cast<size_t>(i) * nc + j) * nm + k]; };
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nc; ++j)
      for (int k = 0; k < nm; ++k) {
        w::Combiner c;
        c.terms = w::kAllTerms;
        c.weights = {1.0, ws[i], wc[j]};
        c.margin_weight = wm[k];
        at(i, j, k) = chooseThreshold(c, samples, frames, bagless, fp_weight, max_fp_rate).objective;
      }
  Direction best;
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nc; ++j)
      for (int k = 0; k < nm; ++k) {
        double sum = 0;
        int n = 0;
        for (int a = std::max(0, i - 1); a <= std::min(ns - 1, i + 1); ++a)
          for (int b = std::max(0, j - 1); b <= std::min(nc - 1, j + 1); ++b)
            for (int c = std::max(0, k - 1); c <= std::min(nm - 1, k + 1); ++c) sum += at(a, b, c), ++n;
        if (sum / n > best.smoothed) {
          best.smoothed = sum / n;
          best.objective = at(i, j, k);
          best.shape = ws[i];
          best.colour = wc[j];
          best.margin = wm[k];
        }
      }
  return best;
}

double iouOf(const cv::Rect& a, const cv::Rect& b) {
  const double i = (a & b).area();
  const double u = static_cast<double>(a.area()) + b.area() - i;
  return u > 0 ? i / u : 0;
}

bool centreIn(const cv::Rect& box, const std::vector<cv::Rect>& labels) {
  const double cx = box.x + box.width * 0.5, cy = box.y + box.height * 0.5;
  for (const cv::Rect& l : labels)
    if (cx >= l.x && cx < l.x + l.width && cy >= l.y && cy < l.y + l.height) return true;
  return false;
}

w::GaussianRatio fitRatio(const std::string& name, const std::vector<double>& pos, const std::vector<double>& neg) {
  auto stats = [](const std::vector<double>& v, double& mean, double& sd) {
    std::vector<double> f;
    for (double x : v)
      if (std::isfinite(x)) f.push_back(x);
    if (f.size() < 2) {
      mean = 0;
      sd = 1;
      return;
    }
    mean = std::accumulate(f.begin(), f.end(), 0.0) / f.size();
    double ss = 0;
    for (double x : f) ss += (x - mean) * (x - mean);
    sd = std::max(std::sqrt(ss / (f.size() - 1)), 0.05);  // floor: a feature never becomes a hard gate
  };
  w::GaussianRatio r;
  r.feature = name;
  stats(pos, r.pos_mean, r.pos_sd);
  stats(neg, r.neg_mean, r.neg_sd);
  r.clamp = 5.0;
  return r;
}

// Weighted logistic regression by Newton's method (ridge 1e-2 on the weights); classes
// weighted to equal total weight so the few positives count as much as the many negatives.
void fitLogistic(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, Eigen::VectorXd& beta) {
  const int n = static_cast<int>(x.rows()), d = static_cast<int>(x.cols());
  Eigen::MatrixXd a(n, d + 1);
  a << Eigen::VectorXd::Ones(n), x;
  const double npos = y.sum(), nneg = n - npos;
  Eigen::VectorXd cw(n);
  for (int i = 0; i < n; ++i) cw[i] = y[i] > 0.5 ? n / (2 * std::max(npos, 1.0)) : n / (2 * std::max(nneg, 1.0));
  beta = Eigen::VectorXd::Zero(d + 1);
  for (int it = 0; it < 50; ++it) {
    const Eigen::VectorXd p = ((-(a * beta)).array().exp() + 1.0).inverse().matrix();
    const Eigen::VectorXd g = a.transpose() * (cw.array() * (p - y).array()).matrix();
    Eigen::VectorXd wdiag = cw.array() * p.array() * (1 - p.array());
    Eigen::MatrixXd h = a.transpose() * wdiag.asDiagonal() * a;
    Eigen::VectorXd ridge = Eigen::VectorXd::Constant(d + 1, 1e-2);
    ridge[0] = 1e-6;
    h.diagonal() += ridge;
    const Eigen::VectorXd step = h.ldlt().solve(g + (ridge.array() * beta.array()).matrix());
    beta -= step;
    if (step.norm() < 1e-9) break;
  }
}

std::vector<int> parseInts(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string t;
  while (std::getline(ss, t, ',')) {
    if (t.empty()) continue;
    out.push_back(std::stoi(t));
  }
  return out;
}

// The whitened-hog detector as hog-detector runs it (HogDetector, NMS, threshold) on sequence folders.
int evaluate(const std::string& model_path, const std::string& terms, double threshold,
             const std::vector<std::string>& dirs, const rgbd::FrameSegmenterParams& segmenter_params, int min_side,
             bool per_frame) {
  if (dirs.empty()) throw std::invalid_argument("--evaluate needs sequence folders");
  rgbd::DetectorParams params;
  params.methods = {rgbd::DetectionMethod::kWhitenedHog};
  params.whitened_model = model_path;
  params.whitened_terms = w::parseTerms(terms);
  params.whitened_threshold = threshold;
  params.whitened_min_side_px = min_side;
  rgbd::HogDetector detector(params);
  rgbd::FrameSegmenter segmenter(segmenter_params);
  int all_labelled = 0, all_correct = 0, all_bagless = 0, all_fp_bagless = 0, all_fp = 0, all_frames = 0;
  double cpu_ms = 0;
  std::cout << "| sequence | labelled frames | found | frames without a bag | false positives there | false "
               "positives, all frames |\n|---|---|---|---|---|---|\n";
  for (const std::string& dir : dirs) {
    const rgbd::SequenceFolder seq = rgbd::SequenceFolder::open(dir);
    int labelled = 0, correct = 0, bagless = 0, fp_bagless = 0, fp = 0;
    for (size_t i = 0; i < seq.size(); ++i) {
      rgbd::RgbdFrame frame = seq.load(i);
      frame.seq = static_cast<int64_t>(i);
      const rgbd::Segmentation seg = segmenter.compute(frame);
      const auto c0 = std::clock();
      const rgbd::DetectionList list = detector.detect(frame, seg);
      cpu_ms += 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      std::vector<cv::Rect> labels;
      for (const auto& l : seq.labels(i)) labels.push_back(l.box);
      labels.empty() ? ++bagless : ++labelled;
      for (const rgbd::Detection& d : list.detections)
        if (!centreIn(d.box, labels)) ++fp;  // every reported hypothesis outside the labels
      if (per_frame) {
        // The best hypothesis, and the best one on the bag: how far the threshold is from each.
        const rgbd::Detection* on_bag = nullptr;
        for (const rgbd::Detection& d : list.detections)
          if (centreIn(d.box, labels) && (!on_bag || d.score > on_bag->score)) on_bag = &d;
        std::printf("  %s frame %zu: best ", seq.name().c_str(), i);
        if (list.best < 0) {
          std::printf("none");
        } else {
          const rgbd::Detection& b = list.detections[list.best];
          std::printf("p %.3f z %.1f at %d,%d %dx%d%s", b.score, b.hog_score, b.box.x, b.box.y, b.box.width,
                      b.box.height, centreIn(b.box, labels) ? " (bag)" : "");
        }
        if (on_bag) std::printf("; on the bag p %.3f z %.1f", on_bag->score, on_bag->hog_score);
        std::vector<float> zs;
        for (const rgbd::Detection& d : list.detections) zs.push_back(d.hog_score);
        std::sort(zs.rbegin(), zs.rend());
        if (zs.size() > 1) std::printf("; z 2nd %.1f, median %.1f of %zu", zs[1], zs[zs.size() / 2], zs.size());
        std::printf("\n");
      }
      if (list.best < 0) continue;
      const bool ok = centreIn(list.detections[list.best].box, labels);
      if (!labels.empty() && ok) ++correct;
      if (labels.empty()) ++fp_bagless;
    }
    std::printf("| %s | %d | %.2f | %d | %.2f | %.2f |\n", seq.name().c_str(), labelled,
                labelled ? static_cast<double>(correct) / labelled : 0.0, bagless,
                bagless ? static_cast<double>(fp_bagless) / bagless : 0.0,
                seq.size() ? static_cast<double>(fp) / seq.size() : 0.0);
    all_labelled += labelled;
    all_correct += correct;
    all_bagless += bagless;
    all_fp_bagless += fp_bagless;
    all_fp += fp;
    all_frames += static_cast<int>(seq.size());
  }
  std::printf("| all | %d | %.3f | %d | %.3f | %.3f |\n", all_labelled,
              all_labelled ? static_cast<double>(all_correct) / all_labelled : 0.0, all_bagless,
              all_bagless ? static_cast<double>(all_fp_bagless) / all_bagless : 0.0,
              all_frames ? static_cast<double>(all_fp) / all_frames : 0.0);
  std::printf("whitened-hog (%s, threshold %.3f): %.2f ms CPU per frame (detection only, %d frames)\n", terms.c_str(),
              detector.whitenedThreshold(), all_frames ? cpu_ms / all_frames : 0.0, all_frames);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-train-detector: learns the whitened-hog model (LDA templates, background HOG statistics, shape "
               "and colour terms, combiner weights and thresholds) from generated scenes and optional photos; writes "
               "a JSON model file for hog-detector --model / rgbd-eval --model"};
  std::string out, template_seeds = "11,12", calib_seeds = "21,22,23", presets_arg;
  std::vector<std::string> photos, background_dirs;
  int frames = 8, clusters = 6, background_every = 8, window_cells = 8, margin_cells = 1, min_label_side = 16;
  int min_segment_side = 12;
  bool generated_templates = true, bagless_copies = true;
  double lambda_factor = 0.01, fp_weight = 1.0, blur_sigma = 1.2;
  std::vector<double> box_scales{1.0, 1.25};
  app.add_option("--out", out, "Model file to write (JSON); required unless --evaluate");
  app.add_option("--template-seeds", template_seeds,
                 "rgbd-synth seeds of the frames for background statistics and templates (the evaluation suite uses "
                 "seed 1)")
      ->capture_default_str();
  app.add_option("--calib-seeds", calib_seeds, "Seeds of the frames that fit the terms, weights and thresholds")
      ->capture_default_str();
  app.add_option("--frames", frames, "Frames per preset and seed")->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--presets", presets_arg, "Comma-separated preset names (default: all 13 of rgbd-synth --list)");
  app.add_option("--prototype", photos, "A photo of an object (whole image = the object); one template each")
      ->check(CLI::ExistingFile);
  app.add_flag("--generated-templates,!--no-generated-templates", generated_templates,
               "Templates from the bags of the template frames (k-means of their HOG)")
      ->capture_default_str();
  app.add_flag("--bagless-copies,!--no-bagless-copies", bagless_copies,
               "Also calibrate on each preset's room with its bags removed (half the frames): more frames without a bag "
               "for the thresholds")
      ->capture_default_str();
  app.add_option("--clusters", clusters, "Generated templates (k-means clusters of the bag boxes)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--background", background_dirs,
                 "Also accumulate background statistics over the frames of this sequence folder (unlabelled use)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--background-every", background_every,
                 "Background statistics from every N-th template frame (the autocovariance costs ~0.3 s per frame)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--window-cells", window_cells, "Canonical window side in 8-px cells")
      ->capture_default_str()
      ->check(CLI::Range(3, 12));
  app.add_option("--margin-cells", margin_cells, "Cells around a segment box in which the window slides")
      ->capture_default_str()
      ->check(CLI::Range(0, 4));
  app.add_option("--box-scales", box_scales, "Box sizes searched, in windows (1 = the box is the window)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--blur-sigma", blur_sigma,
                 "Gaussian blur (pixels of the 64-px canonical window) before every HOG of the model: templates, "
                 "background, detection (0 = none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 8.0));
  app.add_option("--lambda", lambda_factor, "Regulariser: lambda = this x the mean variance of a HOG value")
      ->capture_default_str();
  double max_fp_rate = -1;
  app.add_option("--max-fp-rate", max_fp_rate,
                 "Threshold choice: the most correct calibration frames with at most this many false positives per "
                 "frame without a bag (< 0: --fp-weight's trade-off instead)")
      ->capture_default_str();
  double margin_weight = -1;
  app.add_option("--margin-weight", margin_weight,
                 "Weight of a segment's margin over its frame's other segments, per unit of z (< 0: searched, 0 to 2, "
                 "with the shape and colour weights on the calibration frames)")
      ->capture_default_str();
  app.add_option("--fp-weight", fp_weight,
                 "Threshold choice maximises correct frames - this x false positives on the calibration frames")
      ->capture_default_str();
  app.add_option("--min-label-side", min_label_side, "Bag boxes thinner than this (pixels) are not positives")
      ->capture_default_str();
  app.add_option("--whitened-min-side", min_segment_side, "As hog-detector's: thinner segment boxes are not scored")
      ->capture_default_str();
  rgbd::FrameSegmenterOptions segmenter_options;
  rgbd::addFrameSegmenterOptions(app, segmenter_options);
  std::string evaluate_model, evaluate_terms = "hog,shape,colour";
  std::vector<std::string> evaluate_dirs;
  double evaluate_threshold = -1;
  app.add_option("--evaluate", evaluate_model,
                 "Instead of training: run this model on the sequence folders given after it and print, per folder, "
                 "the fraction of labelled frames found and the false positives per frame without a bag")
      ->check(CLI::ExistingFile);
  app.add_option("--evaluate-terms", evaluate_terms, "--evaluate: terms (as hog-detector --whitened-terms)")
      ->capture_default_str();
  app.add_option("--evaluate-threshold", evaluate_threshold, "--evaluate: threshold (< 0 = the model's)")
      ->capture_default_str();
  bool per_frame = false;
  app.add_flag("--per-frame", per_frame, "--evaluate: also print each frame's best hypothesis and the best one on the bag");
  app.add_option("sequences", evaluate_dirs, "--evaluate: sequence folders (labels.csv; a frame without a label has "
                                             "no bag)")
      ->check(CLI::ExistingDirectory);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  if (std::getenv("RGBD_TRAIN_DEBUG")) spdlog::set_level(spdlog::level::debug);
  if (!evaluate_model.empty()) {
    try {
      return evaluate(evaluate_model, evaluate_terms, evaluate_threshold, evaluate_dirs, segmenter_options.load(),
                      min_segment_side, per_frame);
    } catch (const std::exception& e) {
      std::cerr << "rgbd-train-detector: " << e.what() << "\n";
      return 1;
    }
  }
  if (out.empty()) {
    std::cerr << "rgbd-train-detector: give --out FILE (or --evaluate MODEL SEQ...)\n";
    return 2;
  }
  try {
    const auto t_start = std::clock();
    std::vector<std::string> presets;
    if (presets_arg.empty()) {
      presets = rgbd::synth::presetNames();
    } else {
      std::stringstream ss(presets_arg);
      std::string t;
      while (std::getline(ss, t, ','))
        if (!t.empty()) presets.push_back(t);
    }
    for (const std::string& p : presets) rgbd::synth::preset(p);  // throws naming the valid ones
    const std::vector<int> tseeds = parseInts(template_seeds), cseeds = parseInts(calib_seeds);
    if (tseeds.empty() || cseeds.empty()) throw std::invalid_argument("give at least one template and one calib seed");
    if (!generated_templates && photos.empty())
      throw std::invalid_argument("no templates: give --prototype or leave --generated-templates on");

    w::Model model;
    model.window_cells = window_cells;
    model.margin_cells = margin_cells;
    model.box_scales = box_scales;
    model.blur_sigma = blur_sigma;
    const int blocks = model.blocksPerSide();
    const rgbd::hog::HogExtractor extractor;

    // ---- 1. background statistics and positives
    w::BackgroundStats bg(blocks - 1);
    std::vector<Eigen::VectorXf> positives;
    std::vector<double> pos_aspect, pos_light;
    int template_frames = 0, background_frames = 0;
    auto addBackground = [&](const cv::Mat& color) {
      bg.accumulate(w::blurredGrid(extractor, color, model.blur_sigma));
      cv::Mat half;
      cv::resize(color, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);  // coarser: larger objects' statistics
      bg.accumulate(w::blurredGrid(extractor, half, model.blur_sigma));
      ++background_frames;
    };
    for (int seed : tseeds)
      for (const std::string& name : presets) {
        rgbd::synth::SequenceSpec spec = rgbd::synth::preset(name);
        spec.frames = frames;
        const rgbd::synth::SequenceGenerator gen(spec, static_cast<uint64_t>(seed));
        for (int i = 0; i < gen.size(); ++i) {
          const rgbd::synth::SynthFrame f = gen.render(i);
          if (template_frames++ % background_every == 0) addBackground(f.frame.color);
          for (const auto& l : f.labels) {
            if (std::min(l.box.width, l.box.height) < min_label_side) continue;
            const auto grid = w::canonicalGrid(extractor, f.frame.color, l.box, window_cells, margin_cells, model.blur_sigma);
            if (grid.empty()) continue;
            positives.push_back(w::windowVector(grid, margin_cells, margin_cells, blocks));
            pos_aspect.push_back(static_cast<double>(l.box.width) / l.box.height);
            cv::Mat lab;
            cv::cvtColor(f.frame.color(l.box), lab, cv::COLOR_RGB2Lab);
            pos_light.push_back(cv::mean(lab)[0] * 100.0 / 255.0);
          }
        }
      }
    for (const std::string& dir : background_dirs) {
      const rgbd::SequenceFolder seq = rgbd::SequenceFolder::open(dir);
      for (size_t i = 0; i < seq.size(); ++i) addBackground(seq.load(i).color);
    }
    bg.finish();
    spdlog::info("background: {} frames ({} blocks); {} bag boxes from {} template frames", background_frames,
                 bg.blocks(), positives.size(), template_frames);
    const Eigen::MatrixXd sigma = bg.windowCovariance(blocks, blocks);
    const Eigen::VectorXd mu_bg = bg.windowMean(blocks, blocks);
    // The stationary construction need not be positive definite from finite frames: the
    // regulariser doubles until it is (logged).
    model.lambda = lambda_factor * bg.gamma(0, 0).diagonal().mean();
    Eigen::LLT<Eigen::MatrixXd> llt;
    for (int attempt = 0;; ++attempt) {
      Eigen::MatrixXd reg = sigma;
      reg.diagonal().array() += model.lambda;
      llt.compute(reg);
      if (llt.info() == Eigen::Success) break;
      if (attempt == 20) throw std::runtime_error("background covariance not positive definite");
      model.lambda *= 2;
      spdlog::info("covariance not positive definite; lambda raised to {:.3g}", model.lambda);
    }
    {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(sigma, Eigen::EigenvaluesOnly);
      spdlog::info("window covariance {}x{}: eigenvalues {:.3g} .. {:.3g}, lambda {:.3g}", sigma.rows(), sigma.cols(),
                   es.eigenvalues().minCoeff(), es.eigenvalues().maxCoeff(), model.lambda);
    }
    model.background_mean = bg.mean();
    model.background_cov0 = bg.gamma(0, 0);
    auto addTemplate = [&](const std::string& name, const Eigen::VectorXd& mu_pos, int examples) {
      const Eigen::VectorXd wv = llt.solve(mu_pos - mu_bg);
      w::Template t;
      t.name = name;
      t.w = wv.cast<float>();
      t.offset = static_cast<float>(wv.dot(mu_bg));
      t.norm = static_cast<float>(std::sqrt(std::max(wv.dot(mu_pos - mu_bg), 1e-12)));
      t.examples = examples;
      model.templates.push_back(std::move(t));
    };
    if (generated_templates) {
      if (positives.size() < static_cast<size_t>(clusters))
        throw std::runtime_error("only " + std::to_string(positives.size()) + " bag boxes for " +
                                 std::to_string(clusters) + " clusters: more --frames or --template-seeds");
      cv::Mat data(static_cast<int>(positives.size()), static_cast<int>(positives[0].size()), CV_32F);
      for (int r = 0; r < data.rows; ++r)
        std::copy(positives[r].data(), positives[r].data() + positives[r].size(), data.ptr<float>(r));
      cv::Mat labels, centres;
      cv::setRNGSeed(12345);  // deterministic k-means++ seeding
      cv::kmeans(data, clusters, labels, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-4),
                 3, cv::KMEANS_PP_CENTERS, centres);
      for (int k = 0; k < clusters; ++k) {
        int n = 0;
        double aspect = 0, light = 0;
        for (int r = 0; r < data.rows; ++r)
          if (labels.at<int>(r) == k) {
            ++n;
            aspect += pos_aspect[r];
            light += pos_light[r];
          }
        if (n == 0) continue;
        Eigen::VectorXd mu = Eigen::Map<const Eigen::VectorXf>(centres.ptr<float>(k), centres.cols).cast<double>();
        char name[96];
        std::snprintf(name, sizeof name, "generated-%d: %d bags, box w/h %.2f, L* %.0f", k, n, aspect / n, light / n);
        addTemplate(name, mu, n);
      }
    }
    for (const std::string& path : photos) {
      const rgbd::Prototype p = rgbd::loadPrototype(path);
      const auto grid = w::canonicalGrid(extractor, p.image, cv::Rect(0, 0, p.image.cols, p.image.rows), window_cells,
                                         margin_cells, model.blur_sigma);
      addTemplate("photo: " + path, w::windowVector(grid, margin_cells, margin_cells, blocks).cast<double>(), 1);
    }
    for (const auto& t : model.templates) spdlog::info("template {} (norm {:.2f})", t.name, t.norm);

    // ---- 2. calibration: terms, combiners, thresholds
    model.shape.assign(4, w::GaussianRatio{});
    model.colour_llr.assign(w::kColourBins, 0.0);
    model.combiners = {w::Combiner{w::kHogTerm, {1, 0, 0}, 0, 0}};
    const w::Scorer hog_only(model, w::kHogTerm, min_segment_side);
    rgbd::FrameSegmenter segmenter(segmenter_options.load());
    std::vector<SegmentSample> samples;
    std::vector<FrameInfo> frame_info;
    for (int seed : cseeds)
      for (const std::string& name : presets)
        for (int copy = 0; copy < (bagless_copies ? 2 : 1); ++copy) {
        rgbd::synth::SequenceSpec spec = rgbd::synth::preset(name);
        spec.frames = frames;
        if (copy == 1) {
          // The same room without its bags: frames where any detection is a false positive.
          if (spec.bags.empty()) continue;
          spec.bags.clear();
          spec.frames = std::max(1, frames / 2);
        }
        const rgbd::synth::SequenceGenerator gen(spec, static_cast<uint64_t>(seed));
        for (int i = 0; i < gen.size(); ++i) {
          rgbd::synth::SynthFrame f = gen.render(i);
          f.frame.seq = static_cast<int64_t>(frame_info.size());
          const rgbd::Segmentation seg = segmenter.compute(f.frame);
          std::vector<cv::Rect> labels;
          for (const auto& l : f.labels) labels.push_back(l.box);
          const int fi = static_cast<int>(frame_info.size());
          frame_info.push_back({!labels.empty()});
          const auto hists = w::Scorer::colourHistograms(f.frame.color, seg);
          if (spdlog::should_log(spdlog::level::debug)) {
            for (const rgbd::Segment& sg : seg.segments)
              for (const cv::Rect& l : labels)
                if (iouOf(sg.bbox, l) > 0.05)
                  spdlog::debug("{} frame {}: label {}x{}+{}+{} segment {} box {}x{}+{}+{} iou {:.2f} points {}", name, i,
                                l.width, l.height, l.x, l.y, sg.id, sg.bbox.width, sg.bbox.height, sg.bbox.x,
                                sg.bbox.y, iouOf(sg.bbox, l), sg.num_points);
          }
          const auto scores = hog_only.score(f.frame.color, seg);
          for (const w::SegmentScore& s : scores) {
            size_t k = 0;
            while (seg.segments[k].id != s.segment_id) ++k;
            const rgbd::Segment& sg = seg.segments[k];
            SegmentSample smp;
            smp.frame = fi;
            smp.hog = s.hog;
            smp.box = s.box;
            smp.window_in_label = centreIn(s.box, labels);
            double best_iou = 0;
            for (const cv::Rect& l : labels) best_iou = std::max(best_iou, iouOf(sg.bbox, l));
            smp.positive = centreIn(sg.bbox, labels) && best_iou >= 0.3;
            smp.negative = !centreIn(sg.bbox, labels) && best_iou < 0.1;
            smp.shape_features = w::shapeFeatures(sg);
            smp.hist = hists[k];
            samples.push_back(std::move(smp));
          }
        }
      }
    const int bagless = static_cast<int>(std::count_if(frame_info.begin(), frame_info.end(),
                                                       [](const FrameInfo& f) { return !f.labelled; }));
    const int labelled = static_cast<int>(frame_info.size()) - bagless;
    int npos = 0, nneg = 0;
    for (const auto& s : samples) {
      npos += s.positive;
      nneg += s.negative;
    }
    spdlog::info("calibration: {} frames ({} without a bag), {} segments: {} bag, {} other", frame_info.size(), bagless,
                 samples.size(), npos, nneg);
    if (const char* dump = std::getenv("RGBD_TRAIN_DUMP")) {
      // Every calibration segment's raw terms as CSV, to study combiners outside the tool
      // (README): the z of the HOG term, the shape features, the window and the colour bins.
      std::FILE* f = std::fopen(dump, "w");
      if (!f) throw std::runtime_error(std::string("RGBD_TRAIN_DUMP '") + dump + "': cannot write");
      std::fprintf(f, "frame,labelled,positive,negative,in_label,hog,e0,e1,e2,h,x,y,w,h_px,hist\n");
      for (const auto& s : samples) {
        std::fprintf(f, "%d,%d,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%d,%d,", s.frame,
                     frame_info[s.frame].labelled ? 1 : 0, s.positive, s.negative, s.window_in_label, s.hog,
                     s.shape_features[0], s.shape_features[1], s.shape_features[2], s.shape_features[3], s.box.x,
                     s.box.y, s.box.width, s.box.height);
        for (int b = 0; b < w::kColourBins; ++b) std::fprintf(f, b ? " %d" : "%d", s.hist[b]);
        std::fprintf(f, "\n");
      }
      std::fclose(f);
    }
    if (npos < 5 || nneg < 5) throw std::runtime_error("too few bag or other segments to calibrate on");

    // Shape: Gaussian ratios per feature.
    for (int k = 0; k < 4; ++k) {
      std::vector<double> p, n;
      for (const auto& s : samples) {
        if (s.positive) p.push_back(s.shape_features[k]);
        if (s.negative) n.push_back(s.shape_features[k]);
      }
      model.shape[k] = fitRatio(w::kShapeFeatureNames[k], p, n);
    }
    // Colour: smoothed bin frequencies of bag and other segment pixels.
    std::vector<double> hp(w::kColourBins, 1.0), hn(w::kColourBins, 1.0);
    for (const auto& s : samples)
      for (int b = 0; b < w::kColourBins; ++b) {
        if (s.positive) hp[b] += s.hist[b];
        if (s.negative) hn[b] += s.hist[b];
      }
    const double sp = std::accumulate(hp.begin(), hp.end(), 0.0), sn = std::accumulate(hn.begin(), hn.end(), 0.0);
    for (int b = 0; b < w::kColourBins; ++b) model.colour_llr[b] = std::log((hp[b] / sp) / (hn[b] / sn));
    for (auto& s : samples) {
      s.shape = 0;
      for (int k = 0; k < 4; ++k) s.shape += model.shape[k](s.shape_features[k]);
      double sum = 0;
      int n = 0;
      for (int b = 0; b < w::kColourBins; ++b) {
        sum += s.hist[b] * model.colour_llr[b];
        n += s.hist[b];
      }
      s.colour = n > 0 ? sum / n : 0;
    }

    // The frame context of each segment (Combiner::margin_weight): its z against its frame's others.
    for (size_t first = 0; first < samples.size();) {
      size_t last = first;
      while (last < samples.size() && samples[last].frame == samples[first].frame) ++last;
      std::vector<cv::Rect> boxes;
      std::vector<double> z;
      for (size_t i = first; i < last; ++i) boxes.push_back(samples[i].box), z.push_back(samples[i].hog);
      const std::vector<double> m = w::frameMargins(boxes, z);
      for (size_t i = first; i < last; ++i) samples[i].margin = m[i - first];
      first = last;
    }

    // Combiners: one logistic regression and threshold per subset of terms.
    nlohmann::json subsets = nlohmann::json::array();
    model.combiners.clear();
    for (int terms = 1; terms <= w::kAllTerms; ++terms) {
      std::vector<int> cols;
      for (int k = 0; k < 3; ++k)
        if (terms & (1 << k)) cols.push_back(k);
      std::vector<const SegmentSample*> train;
      for (const auto& s : samples)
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
      ThresholdChoice best = chooseThreshold(cb, samples, frame_info, bagless, fp_weight, max_fp_rate);
      if (terms & w::kHogTerm) {
        // The fit above sees segments one at a time; Table 1 scores each frame's best segment
        // against every other segment of the frame and against rooms without a bag. So the
        // direction of the combination (shape, colour and margin per unit of z) is chosen on the
        // frames instead, by the threshold objective, smoothed over neighbouring grid points so
        // that a lucky single point does not win; then its scale and bias are refitted on the
        // segments, so that p stays a segment probability.
        const std::vector<double> ws = (terms & w::kShapeTerm) ? grid(0, 3, 0.25) : std::vector<double>{0};
        const std::vector<double> wc = (terms & w::kColourTerm) ? grid(0, 6, 0.5) : std::vector<double>{0};
        const std::vector<double> wm = margin_weight >= 0 ? std::vector<double>{margin_weight} : grid(0, 2, 0.25);
        const Direction d = chooseDirection(ws, wc, wm, samples, frame_info, bagless, fp_weight, max_fp_rate);
        Eigen::MatrixXd xs(train.size(), 1);
        for (size_t i = 0; i < train.size(); ++i)
          xs(i, 0) = train[i]->hog + d.shape * train[i]->shape + d.colour * train[i]->colour + d.margin * train[i]->margin;
        Eigen::VectorXd ab;
        fitLogistic(xs, y, ab);
        if (ab[1] > 0) {
          cb.bias = ab[0];
          cb.weights = {ab[1], ab[1] * d.shape, ab[1] * d.colour};
          cb.margin_weight = ab[1] * d.margin;
          best = chooseThreshold(cb, samples, frame_info, bagless, fp_weight, max_fp_rate);
          spdlog::info("terms {}: direction per unit of z: shape {:.2f} colour {:.2f} margin {:.2f} (objective {:.1f}, "
                       "smoothed {:.2f})",
                       w::termsName(terms), d.shape, d.colour, d.margin, d.objective, d.smoothed);
        }
      }
      cb.threshold = best.threshold;
      cb.train_recall = labelled > 0 ? static_cast<double>(best.correct) / labelled : 0;
      cb.train_fp_per_frame = bagless > 0 ? static_cast<double>(best.fp_bagless) / bagless : 0;
      model.combiners.push_back(cb);
      subsets.push_back({{"terms", w::termsName(terms)}, {"correct_frames", best.correct}, {"false_positives", best.fp},
                         {"false_positives_bagless", best.fp_bagless}});
      spdlog::info("terms {}: weights hog {:.3f} shape {:.3f} colour {:.3f} margin {:.2f} bias {:.3f}; threshold {:.3f}: "
                   "{}/{} frames correct, {} false positives ({} in {} frames without a bag)",
                   w::termsName(terms), cb.weights[0], cb.weights[1], cb.weights[2], cb.margin_weight, cb.bias,
                   cb.threshold, best.correct, labelled, best.fp, best.fp_bagless, bagless);
    }
    model.training = {{"tool", "rgbd-train-detector"},
                      {"template_seeds", tseeds},
                      {"calib_seeds", cseeds},
                      {"frames_per_preset", frames},
                      {"presets", presets},
                      {"photos", photos},
                      {"background_dirs", background_dirs},
                      {"background_frames", background_frames},
                      {"positives", positives.size()},
                      {"calib_frames", frame_info.size()},
                      {"calib_frames_without_bag", bagless},
                      {"calib_bag_segments", npos},
                      {"calib_other_segments", nneg},
                      {"fp_weight", fp_weight},
                      {"bagless_copies", bagless_copies},
                      {"subsets", subsets},
                      {"segmenter_mode", segmenter_options.mode}};
    model.save(out);
    spdlog::info("wrote {} ({} templates) in {:.1f} s CPU", out, model.templates.size(),
                 static_cast<double>(std::clock() - t_start) / CLOCKS_PER_SEC);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rgbd-train-detector: " << e.what() << "\n";
    return 1;
  }
}
