#include "rgbd/training/combiner_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace rgbd::training {

namespace {

constexpr double kNoScore = 1e300;  // a logit beyond any frame's

// ThresholdObjective::generated_fp_cap: the real frames' correct - fp_weight x false positives at
// threshold t, when the generated bag-less frames stay within the cap (else far below any).
double realObjective(const std::vector<FrameInfo>& frames, const std::vector<double>& best,
                     const std::vector<bool>& best_ok, double t, const ThresholdObjective& objective) {
  int real_correct = 0, real_fp = 0, gen_correct = 0, gen_bagless = 0, gen_fp_bagless = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    const bool shown = best[f] >= t, ok = frames[f].labelled && best_ok[f];
    if (frames[f].real) {
      real_correct += shown && ok;
      real_fp += shown && !ok;
    } else {
      gen_correct += shown && ok;
      gen_bagless += !frames[f].labelled;
      gen_fp_bagless += shown && !frames[f].labelled;
    }
  }
  if (gen_fp_bagless > objective.generated_fp_cap * gen_bagless) return -1e9 - gen_fp_bagless;
  return real_correct - objective.fp_weight * real_fp + 1e-3 * gen_correct;
}

}  // namespace

ThresholdChoice chooseThreshold(const whitened::Combiner& c, const std::vector<SegmentSample>& samples,
                                const std::vector<FrameInfo>& frames, const ThresholdObjective& objective) {
  std::vector<double> logits;
  logits.reserve(samples.size());
  for (const auto& s : samples) logits.push_back(c.logit(s.hog, s.shape, s.colour, s.margin));
  return chooseThreshold(logits, samples, frames, objective);
}

ThresholdChoice chooseThreshold(const std::vector<double>& logits, const std::vector<SegmentSample>& samples,
                                const std::vector<FrameInfo>& frames, const ThresholdObjective& objective) {
  // First pass: each frame's best hypothesis and whether it is on the bag.
  std::vector<double> best(frames.size(), -kNoScore);
  std::vector<bool> best_ok(frames.size(), false);
  for (size_t i = 0; i < samples.size(); ++i) {
    const SegmentSample& s = samples[i];
    if (logits[i] > best[s.frame]) {
      best[s.frame] = logits[i];
      best_ok[s.frame] = s.window_in_label;
    }
  }
  double bagless = 0;
  for (const FrameInfo& f : frames)
    if (!f.labelled) bagless += f.real ? objective.real_weight : 1.0;
  std::vector<double> cand;
  for (double b : best)
    if (b > -kNoScore) cand.push_back(b);
  cand.push_back(kNoScore);  // above every frame: no detection at all
  std::sort(cand.begin(), cand.end());
  // Second pass: the objective at every candidate threshold.
  ThresholdChoice out;
  for (size_t k = 0; k < cand.size(); ++k) {
    int correct = 0, fp = 0, fp_bagless = 0;
    double wcorrect = 0, wfp = 0, wfp_bagless = 0;
    for (size_t f = 0; f < frames.size(); ++f) {
      if (best[f] < cand[k]) continue;
      const double wf = frames[f].real ? objective.real_weight : 1.0;
      if (frames[f].labelled && best_ok[f]) {
        ++correct, wcorrect += wf;
      } else {
        ++fp, wfp += wf;
        if (!frames[f].labelled) ++fp_bagless, wfp_bagless += wf;
      }
    }
    const double j = objective.generated_fp_cap >= 0 ? realObjective(frames, best, best_ok, cand[k], objective)
                     : objective.max_fp_rate >= 0
                         ? (wfp_bagless <= objective.max_fp_rate * bagless ? wcorrect - 1e-3 * wfp : -1e9 - wfp)
                         : wcorrect - objective.fp_weight * wfp;
    if (j > out.objective) {
      // Halfway (in logits) to the next lower frame score, a margin for unseen frames.
      const double t = k == 0                  ? cand[0] - 1.0
                       : k + 1 == cand.size() ? cand[k - 1] + 1.0
                                               : 0.5 * (cand[k] + cand[k - 1]);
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

Direction chooseDirection(const std::vector<double>& ws, const std::vector<double>& wc, const std::vector<double>& wm,
                          const std::vector<SegmentSample>& samples, const std::vector<FrameInfo>& frames,
                          const ThresholdObjective& objective) {
  const int ns = static_cast<int>(ws.size()), nc = static_cast<int>(wc.size()), nm = static_cast<int>(wm.size());
  std::vector<double> obj(static_cast<size_t>(ns) * nc * nm);
  auto at = [&](int i, int j, int k) -> double& { return obj[(static_cast<size_t>(i) * nc + j) * nm + k]; };
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nc; ++j)
      for (int k = 0; k < nm; ++k) {
        whitened::Combiner c;
        c.terms = whitened::kAllTerms;
        c.weights = {1.0, ws[i], wc[j]};
        c.margin_weight = wm[k];
        at(i, j, k) = chooseThreshold(c, samples, frames, objective).objective;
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

whitened::GaussianRatio fitRatio(const std::string& name, const std::vector<double>& pos,
                                 const std::vector<double>& neg) {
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
  whitened::GaussianRatio r;
  r.feature = name;
  stats(pos, r.pos_mean, r.pos_sd);
  stats(neg, r.neg_mean, r.neg_sd);
  r.clamp = 5.0;
  return r;
}

void fitLogistic(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, Eigen::VectorXd& beta, double ridge_weight) {
  const int n = static_cast<int>(x.rows()), d = static_cast<int>(x.cols());
  Eigen::MatrixXd a(n, d + 1);
  a << Eigen::VectorXd::Ones(n), x;
  // Classes weighted to equal total weight, so the few positives count as much as the many negatives.
  const double npos = y.sum(), nneg = n - npos;
  Eigen::VectorXd cw(n);
  for (int i = 0; i < n; ++i) cw[i] = y[i] > 0.5 ? n / (2 * std::max(npos, 1.0)) : n / (2 * std::max(nneg, 1.0));
  beta = Eigen::VectorXd::Zero(d + 1);
  for (int it = 0; it < 50; ++it) {
    const Eigen::VectorXd p = ((-(a * beta)).array().exp() + 1.0).inverse().matrix();
    const Eigen::VectorXd g = a.transpose() * (cw.array() * (p - y).array()).matrix();
    Eigen::VectorXd wdiag = cw.array() * p.array() * (1 - p.array());
    Eigen::MatrixXd h = a.transpose() * wdiag.asDiagonal() * a;
    Eigen::VectorXd ridge = Eigen::VectorXd::Constant(d + 1, ridge_weight);
    ridge[0] = 1e-6;
    h.diagonal() += ridge;
    const Eigen::VectorXd step = h.ldlt().solve(g + (ridge.array() * beta.array()).matrix());
    beta -= step;
    if (step.norm() < 1e-9) break;
  }
}

void setFrameMargins(std::vector<SegmentSample>& samples) {
  for (size_t first = 0; first < samples.size();) {
    size_t last = first;
    while (last < samples.size() && samples[last].frame == samples[first].frame) ++last;
    std::vector<cv::Rect> boxes;
    std::vector<double> z;
    for (size_t i = first; i < last; ++i) boxes.push_back(samples[i].box), z.push_back(samples[i].hog);
    const std::vector<double> m = whitened::frameMargins(boxes, z);
    for (size_t i = first; i < last; ++i) samples[i].margin = m[i - first];
    first = last;
  }
}

}  // namespace rgbd::training
