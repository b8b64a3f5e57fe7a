#include "rgbd/hog_detector/whitened.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rgbd::whitened {

using hog::kBlockLength;
using hog::kCellSize;

int parseTerms(const std::string& list) {
  int bits = 0;
  std::stringstream ss(list);
  std::string t;
  while (std::getline(ss, t, ',')) {
    if (t == "hog") bits |= kHogTerm;
    else if (t == "shape") bits |= kShapeTerm;
    else if (t == "colour" || t == "color") bits |= kColourTerm;
    else if (t == "all") bits |= kAllTerms;
    else if (!t.empty()) throw std::invalid_argument("unknown whitened-hog term '" + t + "' (use hog, shape, colour)");
  }
  if (bits == 0) throw std::invalid_argument("whitened-hog: no term selected (use hog, shape, colour)");
  return bits;
}

std::string termsName(int terms) {
  std::string s;
  if (terms & kHogTerm) s += "hog";
  if (terms & kShapeTerm) s += std::string(s.empty() ? "" : ",") + "shape";
  if (terms & kColourTerm) s += std::string(s.empty() ? "" : ",") + "colour";
  return s;
}

// ---------------------------------------------------------------- background

BackgroundStats::BackgroundStats(int max_offset) : max_offset_(max_offset) {
  if (max_offset < 0) throw std::invalid_argument("BackgroundStats: max_offset must be >= 0");
  const int n = (2 * max_offset + 1) * (2 * max_offset + 1);
  sums_.assign(n, Eigen::MatrixXd::Zero(kBlockLength, kBlockLength));
  sum_ = Eigen::VectorXd::Zero(kBlockLength);
}

void BackgroundStats::accumulate(const hog::BlockGrid& grid) {
  if (grid.empty()) return;
  const Eigen::Map<const Eigen::MatrixXf> x(grid.values().data(), kBlockLength,
                                            static_cast<Eigen::Index>(grid.cols()) * grid.rows());
  sum_ += x.cast<double>().rowwise().sum();
  blocks_ += static_cast<int64_t>(grid.cols()) * grid.rows();
  grids_.push_back(grid);  // the pairs are summed around the final mean in finish()
}

void BackgroundStats::finish() {
  if (blocks_ == 0) throw std::runtime_error("background statistics: no HOG blocks were accumulated");
  mean_ = sum_ / static_cast<double>(blocks_);
  for (auto& s : sums_) s.setZero();
  // Biased estimator (pair sums over all blocks, not over the pairs): as for the 1-D
  // autocovariance, every window covariance built from it is positive semi-definite
  // (it is the covariance of the windows of the zero-padded, centred grids).
  for (const hog::BlockGrid& grid : grids_) {
    const int C = grid.cols(), R = grid.rows();
    const Eigen::Map<const Eigen::MatrixXf> xf(grid.values().data(), kBlockLength, static_cast<Eigen::Index>(C) * R);
    const Eigen::MatrixXd x = xf.cast<double>().colwise() - mean_;
    // Only offsets with dy > 0, or dy == 0 and dx >= 0: the others are transposes.
    for (int dy = 0; dy <= max_offset_ && dy < R; ++dy)
      for (int dx = -max_offset_; dx <= max_offset_; ++dx) {
        if (dy == 0 && dx < 0) continue;
        const int xa = std::max(0, -dx), xb = std::min(C, C - dx);  // x in [xa, xb)
        const int n = xb - xa;
        if (n <= 0) continue;
        Eigen::MatrixXd& s = sums_[index(dx, dy)];
        for (int y = 0; y + dy < R; ++y)
          s.noalias() += x.middleCols(static_cast<Eigen::Index>(y) * C + xa, n) *
                         x.middleCols(static_cast<Eigen::Index>(y + dy) * C + xa + dx, n).transpose();
      }
  }
  grids_.clear();
  grids_.shrink_to_fit();
  gamma_.assign(sums_.size(), Eigen::MatrixXd());
  for (int dy = 0; dy <= max_offset_; ++dy)
    for (int dx = -max_offset_; dx <= max_offset_; ++dx) {
      if (dy == 0 && dx < 0) continue;
      const int i = index(dx, dy);
      gamma_[i] = sums_[i] / static_cast<double>(blocks_);
      // Gamma(-d) = Gamma(d)^T; for d = 0 that would assign a matrix its own transpose (aliasing).
      if (dx != 0 || dy != 0) gamma_[index(-dx, -dy)] = gamma_[i].transpose();
    }
  // Gamma(0) must be symmetric; the sums make it so up to rounding.
  Eigen::MatrixXd& g0 = gamma_[index(0, 0)];
  g0 = (0.5 * (g0 + g0.transpose())).eval();  // eval: the right side reads g0 transposed
}

Eigen::MatrixXd BackgroundStats::gamma(int dx, int dy) const {
  if (gamma_.empty()) throw std::logic_error("BackgroundStats: finish() first");
  if (std::abs(dx) > max_offset_ || std::abs(dy) > max_offset_)
    throw std::out_of_range("BackgroundStats: offset beyond max_offset");
  return gamma_[index(dx, dy)];
}

Eigen::MatrixXd BackgroundStats::windowCovariance(int wb, int hb) const {
  if (wb - 1 > max_offset_ || hb - 1 > max_offset_)
    throw std::out_of_range("BackgroundStats: window larger than max_offset + 1 blocks");
  const int n = wb * hb;
  Eigen::MatrixXd s(n * kBlockLength, n * kBlockLength);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int dx = j % wb - i % wb, dy = j / wb - i / wb;
      s.block(i * kBlockLength, j * kBlockLength, kBlockLength, kBlockLength) = gamma_[index(dx, dy)];
    }
  return s;
}

Eigen::VectorXd BackgroundStats::windowMean(int wb, int hb) const { return mean_.replicate(wb * hb, 1); }

Eigen::VectorXd ldaTemplate(const Eigen::MatrixXd& sigma, const Eigen::VectorXd& mu_pos, const Eigen::VectorXd& mu_bg,
                            double lambda) {
  Eigen::MatrixXd a = sigma;
  a.diagonal().array() += lambda;
  const Eigen::LLT<Eigen::MatrixXd> llt(a);
  if (llt.info() != Eigen::Success)
    throw std::runtime_error("LDA: the background covariance is not positive definite (raise lambda)");
  return llt.solve(mu_pos - mu_bg);
}

// ---------------------------------------------------------------- terms

double GaussianRatio::operator()(double x) const {
  if (!std::isfinite(x)) return 0.0;
  const double zp = (x - pos_mean) / pos_sd, zn = (x - neg_mean) / neg_sd;
  const double llr = -0.5 * zp * zp - std::log(pos_sd) + 0.5 * zn * zn + std::log(neg_sd);
  return std::clamp(llr, -clamp, clamp);
}

std::array<double, 4> shapeFeatures(const Segment& s) {
  auto lg = [](float v) { return std::log(std::max(static_cast<double>(v), 0.005)); };  // 5 mm floor: flat segments
  return {lg(s.extent[0]), lg(s.extent[1]), lg(s.extent[2]),
          std::isfinite(s.support_height) ? static_cast<double>(s.support_height) : std::nan("")};
}

int colourBin(const cv::Vec3b& lab) {
  const int l = std::min(lab[0] * kColourBinsL / 256, kColourBinsL - 1);
  // a*, b* in [-48, 48) (8-bit 80..175), 16 wide; beyond clamped to the end bins.
  auto chroma = [](int v, int bins) { return std::clamp((v - 80) / 16, 0, bins - 1); };
  return (l * kColourBinsA + chroma(lab[1], kColourBinsA)) * kColourBinsB + chroma(lab[2], kColourBinsB);
}

double Combiner::logit(double hog, double shape, double colour, double margin) const {
  double t = bias + margin_weight * margin;
  if (terms & kHogTerm) t += weights[0] * hog;
  if (terms & kShapeTerm) t += weights[1] * shape;
  if (terms & kColourTerm) t += weights[2] * colour;
  return t;
}

double Combiner::probability(double hog, double shape, double colour, double margin) const {
  return 1.0 / (1.0 + std::exp(-logit(hog, shape, colour, margin)));
}

double logitOf(double p) {
  if (!(p > 0)) return -std::numeric_limits<double>::infinity();
  if (!(p < 1)) return std::numeric_limits<double>::infinity();
  return std::log(p / (1.0 - p));
}

std::vector<double> frameMargins(const std::vector<cv::Rect>& boxes, const std::vector<double>& z) {
  std::vector<double> out(boxes.size(), 0.0);
  for (size_t i = 0; i < boxes.size(); ++i) {
    double rival = 0;  // no rival: as a blank window (z ~ 0)
    bool any = false;
    for (size_t j = 0; j < boxes.size(); ++j) {
      if (j == i) continue;
      const double inter = (boxes[i] & boxes[j]).area();
      const double uni = static_cast<double>(boxes[i].area()) + boxes[j].area() - inter;
      if (uni > 0 && inter / uni >= kMarginIou) continue;  // the same object, cut another way
      if (!any || z[j] > rival) rival = z[j];
      any = true;
    }
    out[i] = std::clamp(z[i] - rival, -kMarginClamp, kMarginClamp);
  }
  return out;
}

// ---------------------------------------------------------------- model file

namespace {

nlohmann::json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
nlohmann::json vecf(const Eigen::VectorXf& v) { return std::vector<float>(v.data(), v.data() + v.size()); }

[[noreturn]] void bad(const std::string& file, const std::string& why) {
  throw std::runtime_error("model '" + file + "': " + why);
}

const nlohmann::json& key(const nlohmann::json& j, const char* k, const std::string& file) {
  if (!j.is_object() || !j.contains(k)) bad(file, std::string("missing key '") + k + "'");
  return j.at(k);
}

}  // namespace

const Combiner& Model::combiner(int terms) const {
  for (const Combiner& c : combiners)
    if (c.terms == terms) return c;
  throw std::invalid_argument("whitened-hog model has no combiner for the terms '" + termsName(terms) + "'");
}

nlohmann::json Model::toJson() const {
  nlohmann::json j;
  j["format"] = "rgbd-whitened-hog-model";
  j["version"] = 1;
  j["window_cells"] = window_cells;
  j["margin_cells"] = margin_cells;
  j["box_scales"] = box_scales;
  j["lambda"] = lambda;
  j["blur_sigma"] = blur_sigma;
  j["background"]["mean"] = vec(background_mean);
  j["background"]["cov0"] = std::vector<double>(background_cov0.data(), background_cov0.data() + background_cov0.size());
  for (const Template& t : templates)
    j["templates"].push_back({{"name", t.name}, {"offset", t.offset}, {"norm", t.norm}, {"examples", t.examples},
                              {"w", vecf(t.w)}});
  for (const GaussianRatio& g : shape)
    j["shape"].push_back({{"feature", g.feature}, {"pos_mean", g.pos_mean}, {"pos_sd", g.pos_sd},
                          {"neg_mean", g.neg_mean}, {"neg_sd", g.neg_sd}, {"clamp", g.clamp}});
  j["colour_llr"] = colour_llr;
  for (const Combiner& c : combiners)
    j["combiners"].push_back({{"terms", termsName(c.terms)}, {"weights", c.weights}, {"bias", c.bias},
                              {"margin_weight", c.margin_weight},
                              {"threshold", c.threshold}, {"train_recall", c.train_recall},
                              {"train_fp_per_frame", c.train_fp_per_frame}});
  j["training"] = training;
  return j;
}

Model Model::fromJson(const nlohmann::json& j, const std::string& file) {
  Model m;
  try {
    if (!j.is_object() || j.value("format", "") != "rgbd-whitened-hog-model")
      bad(file, "not a whitened-hog model (format must be 'rgbd-whitened-hog-model')");
    if (j.value("version", 0) != 1) bad(file, "unsupported version (this build reads version 1)");
    m.window_cells = key(j, "window_cells", file).get<int>();
    m.margin_cells = key(j, "margin_cells", file).get<int>();
    m.box_scales = key(j, "box_scales", file).get<std::vector<double>>();
    m.lambda = key(j, "lambda", file).get<double>();
    m.blur_sigma = j.value("blur_sigma", 0.0);  // absent in models before the blur
    if (!(m.blur_sigma >= 0 && m.blur_sigma <= 8)) bad(file, "blur_sigma must be in [0, 8] pixels");
    if (m.window_cells < 3 || m.window_cells > 16) bad(file, "window_cells must be in 3..16");
    if (m.margin_cells < 0 || m.margin_cells > 8) bad(file, "margin_cells must be in 0..8");
    if (m.box_scales.empty()) bad(file, "box_scales is empty");
    for (double s : m.box_scales)
      if (!(s >= 0.5 && s <= 4)) bad(file, "box_scales must be in [0.5, 4]");
    const auto& bg = key(j, "background", file);
    const auto mean = key(bg, "mean", file).get<std::vector<double>>();
    const auto cov0 = key(bg, "cov0", file).get<std::vector<double>>();
    if (mean.size() != static_cast<size_t>(kBlockLength)) bad(file, "background mean must have 36 values");
    if (cov0.size() != static_cast<size_t>(kBlockLength * kBlockLength)) bad(file, "background cov0 must have 36x36 values");
    m.background_mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), kBlockLength);
    m.background_cov0 = Eigen::Map<const Eigen::MatrixXd>(cov0.data(), kBlockLength, kBlockLength);
    const auto& ts = key(j, "templates", file);
    if (!ts.is_array() || ts.empty()) bad(file, "no templates");
    for (const auto& t : ts) {
      Template tp;
      tp.name = key(t, "name", file).get<std::string>();
      tp.offset = key(t, "offset", file).get<float>();
      tp.norm = key(t, "norm", file).get<float>();
      tp.examples = t.value("examples", 1);
      const auto w = key(t, "w", file).get<std::vector<float>>();
      if (static_cast<int>(w.size()) != m.descriptorLength())
        bad(file, "template '" + tp.name + "' has " + std::to_string(w.size()) + " weights, the window needs " +
                      std::to_string(m.descriptorLength()));
      if (!(tp.norm > 0) || !std::isfinite(tp.offset)) bad(file, "template '" + tp.name + "' has a bad norm or offset");
      tp.w = Eigen::Map<const Eigen::VectorXf>(w.data(), static_cast<Eigen::Index>(w.size()));
      if (!tp.w.allFinite()) bad(file, "template '" + tp.name + "' has non-finite weights");
      m.templates.push_back(std::move(tp));
    }
    const auto& sh = key(j, "shape", file);
    if (!sh.is_array() || sh.size() != 4) bad(file, "shape must list 4 features");
    for (const auto& g : sh) {
      GaussianRatio r;
      r.feature = key(g, "feature", file).get<std::string>();
      r.pos_mean = key(g, "pos_mean", file).get<double>();
      r.pos_sd = key(g, "pos_sd", file).get<double>();
      r.neg_mean = key(g, "neg_mean", file).get<double>();
      r.neg_sd = key(g, "neg_sd", file).get<double>();
      r.clamp = g.value("clamp", 5.0);
      if (!(r.pos_sd > 0) || !(r.neg_sd > 0)) bad(file, "shape feature '" + r.feature + "' has a standard deviation <= 0");
      m.shape.push_back(r);
    }
    m.colour_llr = key(j, "colour_llr", file).get<std::vector<double>>();
    if (m.colour_llr.size() != static_cast<size_t>(kColourBins))
      bad(file, "colour_llr must have " + std::to_string(kColourBins) + " values");
    for (const auto& c : key(j, "combiners", file)) {
      Combiner cb;
      cb.terms = parseTerms(key(c, "terms", file).get<std::string>());
      cb.weights = key(c, "weights", file).get<std::array<double, 3>>();
      cb.bias = key(c, "bias", file).get<double>();
      cb.threshold = key(c, "threshold", file).get<double>();
      cb.margin_weight = c.value("margin_weight", 0.0);  // absent in models before the margin term
      if (!std::isfinite(cb.margin_weight)) bad(file, "margin_weight must be finite");
      cb.train_recall = c.value("train_recall", 0.0);
      cb.train_fp_per_frame = c.value("train_fp_per_frame", 0.0);
      m.combiners.push_back(cb);
    }
    if (m.combiners.empty()) bad(file, "no combiners");
    m.training = j.value("training", nlohmann::json::object());
  } catch (const nlohmann::json::exception& e) {
    bad(file, std::string("wrong value type (") + e.what() + ")");
  } catch (const std::invalid_argument& e) {
    bad(file, e.what());
  }
  return m;
}

void Model::save(const std::string& path) const {
  std::ofstream out(path);
  out << toJson().dump(1) << "\n";
  if (!out) throw std::runtime_error("model '" + path + "': cannot write");
}

Model Model::load(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) bad(path, "does not exist or is not a file");
  std::ifstream in(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    bad(path, "is not valid JSON");
  }
  return fromJson(j, path);
}

// ---------------------------------------------------------------- scoring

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
  if (model_.templates.empty()) throw std::invalid_argument("whitened-hog model has no templates");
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
            best.prototype = static_cast<int>(t);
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

std::vector<SegmentScore> Scorer::score(const cv::Mat& color, const Segmentation& segmentation) const {
  std::vector<SegmentScore> out;
  const cv::Rect frame(0, 0, color.cols, color.rows);
  std::vector<std::vector<int>> hist;
  if (terms_ & kColourTerm) hist = colourHistograms(color, segmentation);
  for (size_t i = 0; i < segmentation.segments.size(); ++i) {
    const Segment& seg = segmentation.segments[i];
    const cv::Rect box = seg.bbox & frame;
    if (box.empty() || std::min(box.width, box.height) < min_side_) continue;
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
    out.push_back(s);
  }
  // The frame context needs every segment's z first.
  std::vector<cv::Rect> boxes;
  std::vector<double> z;
  for (const SegmentScore& s : out) boxes.push_back(s.box), z.push_back(s.hog);
  const std::vector<double> margins = frameMargins(boxes, z);
  for (size_t i = 0; i < out.size(); ++i) {
    SegmentScore& s = out[i];
    s.margin = (terms_ & kHogTerm) ? static_cast<float>(margins[i]) : 0.0f;
    s.logit = combiner_.logit(s.hog, s.shape, s.colour, s.margin);
    s.probability = static_cast<float>(1.0 / (1.0 + std::exp(-s.logit)));
  }
  return out;
}

}  // namespace rgbd::whitened
