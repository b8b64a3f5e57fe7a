#pragma once
// The whitened-hog method (not in the report; issue #8): per segment,
//  - HOG term: linear discriminant analysis with background statistics
//    (Hariharan, Malik and Ramanan, ECCV 2012): a template w = (Sigma + lambda I)^-1 (mu_pos - mu_bg),
//    mu_bg and Sigma from unlabelled frames, Sigma of any window size built from
//    the stationary autocovariance of HOG blocks at every block offset. The
//    score z = w.(x - mu_bg) / sqrt(w.(mu_pos - mu_bg)) is in background standard
//    deviations (a background window has mean 0, sd 1), so windows and templates
//    compare fairly, and a blank window (all-zero HOG) scores about -w.mu_bg / norm,
//    not high as with histogram intersection.
//    Every segment box is resized to one canonical window (window_cells x window_cells
//    cells, anisotropically: every box size gets the same number of blocks), with a
//    margin of cells around it in which the window slides, at a few box scales.
//  - shape term: sum of Gaussian log-likelihood ratios (bag vs other segments) of
//    log extents and height above the support plane, learned on generated scenes;
//  - colour term: mean log-likelihood ratio of the segment's pixels in a coarse
//    L*a*b* histogram (bag vs other segments), learned likewise;
//  - network terms (issue #32), from dnn-detector's evidence (rgbd/network_evidence.hpp): the
//    COCO network's backpack, handbag and suitcase scores on the segment's crop (as log-odds),
//    and the logit of a linear model of its embedding (pooled class features) learned on the
//    calibration frames' real segments;
//  - a combination of the terms and a threshold on it, one per subset of terms (for the
//    ablation), learned on calibration frames: either logistic (the weighted sum of the terms
//    above) or a forest over the terms' raw features (segment_forest.hpp). In a frame without the
//    network's evidence the combiner of the same terms without the network's scores.
// The model (templates, background statistics, terms, weights, thresholds) is a JSON
// file written by rgbd-train-detector.
#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rgbd/hog_detector/hog.hpp"
#include "rgbd/hog_detector/segment_forest.hpp"
#include "rgbd/network_evidence.hpp"
#include "rgbd/segmentation.hpp"

namespace rgbd::whitened {

/// Term bits (a subset selects one combiner of the model). kAllTerms: the image and geometry terms;
/// the network's two come from dnn-detector's evidence.
enum Term : int {
  kHogTerm = 1,
  kShapeTerm = 2,
  kColourTerm = 4,
  kAllTerms = 7,
  kNetScoresTerm = 8,      ///< the network's bag class scores on the segment's crop
  kNetEmbeddingTerm = 16,  ///< the embedding's linear model
  kNetworkTerms = 24,
  kEveryTerm = 31,
  kAutoTerms = -1          ///< the model's default_terms (DetectorParams, options)
};
/// "hog,shape,colour,net-scores,net-embedding" ("all": the first three; "network": the last two)
/// -> bits; throws std::invalid_argument naming a bad term or an empty set.
int parseTerms(const std::string& list);
std::string termsName(int terms);

/// Stationary background statistics of HOG blocks: the mean block and the
/// autocovariance Gamma(dx, dy) = sum_p (x_p - mu)(x_{p+(dx,dy)} - mu)^T / N over the pairs of
/// every grid, N = all blocks (the biased estimator, so that every window covariance is
/// positive semi-definite), for |dx|, |dy| <= max_offset (block steps).
class BackgroundStats {
 public:
  explicit BackgroundStats(int max_offset = 6);
  /// Adds every block and block pair of one grid (kept until finish()).
  void accumulate(const hog::BlockGrid& grid);
  /// Mean and autocovariances from the accumulated sums; throws std::runtime_error without data.
  void finish();

  int maxOffset() const { return max_offset_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  /// Gamma(dx, dy) (36 x 36); Gamma(-d) = Gamma(d)^T.
  Eigen::MatrixXd gamma(int dx, int dy) const;
  /// The covariance of the descriptor of a window of wb x hb blocks (order: block row by, block
  /// column bx, then the 36 values), entry block (i, j) = Gamma(pos_j - pos_i). wb, hb <= max_offset + 1.
  Eigen::MatrixXd windowCovariance(int wb, int hb) const;
  /// The mean descriptor of such a window (the mean block repeated).
  Eigen::VectorXd windowMean(int wb, int hb) const;
  int64_t blocks() const { return blocks_; }

 private:
  int index(int dx, int dy) const { return (dy + max_offset_) * (2 * max_offset_ + 1) + (dx + max_offset_); }
  int max_offset_;
  std::vector<Eigen::MatrixXd> sums_;   // sum of x_p x_{p+d}^T per offset
  std::vector<hog::BlockGrid> grids_;
  Eigen::VectorXd sum_;
  int64_t blocks_ = 0;
  Eigen::VectorXd mean_;
  std::vector<Eigen::MatrixXd> gamma_;
};

/// The LDA template: solves (sigma + lambda I) w = mu_pos - mu_bg by Cholesky (LLT).
Eigen::VectorXd ldaTemplate(const Eigen::MatrixXd& sigma, const Eigen::VectorXd& mu_pos, const Eigen::VectorXd& mu_bg,
                            double lambda);

struct Template {
  std::string name;       ///< where it came from (photo path, or generated cluster)
  Eigen::VectorXf w;      ///< window descriptor weights
  float offset = 0.0f;    ///< w . mu_bg
  float norm = 1.0f;      ///< sqrt(w . (mu_pos - mu_bg)): the score of the positive mean
  int examples = 1;       ///< positives averaged into mu_pos
};

/// One 1-D Gaussian log-likelihood ratio: log N(x; pos) - log N(x; neg), clamped to +-clamp.
struct GaussianRatio {
  std::string feature;
  double pos_mean = 0, pos_sd = 1, neg_mean = 0, neg_sd = 1;
  double clamp = 5.0;
  double operator()(double x) const;
};

/// Shape features of a segment, in GaussianRatio order: log extent 0, 1, 2 (metres),
/// support height (metres; NaN when the segmenter found no plane).
std::array<double, 4> shapeFeatures(const Segment& s);
inline const char* const kShapeFeatureNames[4] = {"log_extent0_m", "log_extent1_m", "log_extent2_m",
                                                   "support_height_m"};

/// Colour bins of an 8-bit L*a*b* pixel (OpenCV's scaling: L*255/100, a+128, b+128).
inline constexpr int kColourBinsL = 4, kColourBinsA = 6, kColourBinsB = 6;
inline constexpr int kColourBins = kColourBinsL * kColourBinsA * kColourBinsB;
int colourBin(const cv::Vec3b& lab8);

/// The network terms of a segment, as the combiner adds them.
struct NetworkFeatures {
  double embedding = 0;                    ///< the embedding model's logit
  double backpack = 0, handbag = 0, suitcase = 0;  ///< the class scores' log-odds (NetworkTerm::scoreLogit)
};

/// Combination of the terms in `terms` (bits): logistic, p = 1 / (1 + exp(-(bias + sum weight_k term_k))),
/// or, when `forest` is not empty, the forest's probability over forestInput(terms, ...).
struct Combiner {
  int terms = kAllTerms;
  std::array<double, 3> weights{0, 0, 0};  ///< hog, shape, colour (0 for terms outside the subset)
  /// embedding, backpack, handbag, suitcase (kNetEmbeddingTerm, kNetScoresTerm; 0 outside the subset).
  std::array<double, 4> network_weights{0, 0, 0, 0};
  double bias = 0;
  double threshold = 0.5;                   ///< on p: hypotheses below it are not reported
  double train_recall = 0, train_fp_per_frame = 0;  ///< on the calibration frames
  /// Frame context: the logit gains margin_weight x the segment's margin, its z minus the best z
  /// of the frame's other segments (boxes overlapping it by IoU < kMarginIou), clamped to
  /// +-kMarginClamp. A bag stands out of its frame; in a room without one the best segment
  /// has rivals (chair backs and seats score alike). 0 = the segment alone (older models).
  double margin_weight = 0;
  SegmentForest forest;  ///< empty: the logistic combination
  /// bias + the weighted terms: thresholds are compared here, where p = sigmoid(logit) near 1
  /// (bags scoring 20 and more) still differ.
  double logit(double hog, double shape, double colour, double margin = 0, const NetworkFeatures& net = {}) const;
  double probability(double hog, double shape, double colour, double margin = 0,
                     const NetworkFeatures& net = {}) const;
};

/// The network's terms: how dnn-detector's evidence becomes NetworkFeatures.
struct NetworkTerm {
  /// EvidenceExtractor::features() of the evidence it was trained on: other evidence is not scored.
  std::string features;
  /// The embedding's logistic model on standardised values: bias + weights . ((e - mean) / scale).
  std::vector<float> mean, scale, weights;
  double bias = 0;
  bool empty() const { return features.empty(); }
  /// The embedding model's logit; 0 when the embedding's length is not the model's.
  double embeddingLogit(const std::vector<float>& embedding) const;
  /// log(p / (1 - p)) with p clamped to [1e-4, 1 - 1e-4]: the network's scores are often ~0.001.
  static double scoreLogit(float p);
  NetworkFeatures featuresOf(const SegmentEvidence& evidence) const;
};

/// log(p / (1 - p)): -inf for p <= 0, +inf for p >= 1.
double logitOf(double p);
/// A forest's probability as a finite logit: p clamped to [1e-6, 1 - 1e-6] first.
double forestLogit(double p);

inline constexpr double kMarginIou = 0.3, kMarginClamp = 10.0;
/// Per window, its z minus the best z of the windows that overlap it by IoU < kMarginIou
/// (against 0, a blank window's z, when there is none), clamped to +-kMarginClamp.
std::vector<double> frameMargins(const std::vector<cv::Rect>& boxes, const std::vector<double>& z);

struct Model {
  int window_cells = 8;                 ///< canonical window: window_cells x window_cells cells of 8 px
  int margin_cells = 1;                 ///< cells around the box in which the window slides
  std::vector<double> box_scales{1.0, 1.25};  ///< the box spans window_cells * s cells
  double lambda = 0;                    ///< regulariser added to Sigma's diagonal
  /// Gaussian blur (sigma, pixels of the canonical image; 0 = none, as in models before it) before
  /// the HOG of every canonical window and of the background frames. The Kinect's colour noise
  /// is per pixel: on a dark bag in a dark room it makes most of the gradient energy.
  double blur_sigma = 0;
  /// Segments of fewer cloud points are not scored (0 = all, as in models before it). The model is
  /// calibrated on the segments it scores, so the bound travels with it: the segmenter may keep a
  /// mug's handle for its own sake without the detector meeting fragments it never learned.
  int min_segment_points = 0;
  Eigen::VectorXd background_mean;      ///< 36: mean HOG block of the background frames
  Eigen::MatrixXd background_cov0;      ///< 36 x 36: Gamma(0, 0) (kept for inspection)
  std::vector<Template> templates;
  std::vector<GaussianRatio> shape;     ///< kShapeFeatureNames order
  std::vector<double> colour_llr;       ///< kColourBins: log P(bin | bag) - log P(bin | other)
  std::vector<Combiner> combiners;      ///< one per term subset
  NetworkTerm network;                  ///< empty in models without the network's terms
  /// The terms that decide unless others are asked for (kAutoTerms); kAllTerms in models before it.
  int default_terms = kAllTerms;
  nlohmann::json training;              ///< how it was made (seeds, counts), for the record

  int blocksPerSide() const { return window_cells - 1; }
  int descriptorLength() const { return blocksPerSide() * blocksPerSide() * hog::kBlockLength; }
  /// The combiner of a subset; throws std::invalid_argument when the model has none for it.
  const Combiner& combiner(int terms) const;

  nlohmann::json toJson() const;
  /// Throws std::runtime_error "model 'FILE': reason" on a missing key or bad size.
  static Model fromJson(const nlohmann::json& j, const std::string& file = "(json)");
  void save(const std::string& path) const;
  /// Throws std::runtime_error with a one-line reason naming the file.
  static Model load(const std::string& path);
};

/// The canonical image of a box: the box resized to (window_cells * s) cells square plus
/// margin_cells on each side (outside the frame: replicated border), blurred by blur_sigma
/// (Model::blur_sigma). Returns its HOG grid.
hog::BlockGrid canonicalGrid(const hog::HogExtractor& extractor, const cv::Mat& color, const cv::Rect& box,
                             int box_cells, int margin_cells, double blur_sigma = 0);
/// The HOG grid of a whole image after the model's blur (background statistics).
hog::BlockGrid blurredGrid(const hog::HogExtractor& extractor, const cv::Mat& image, double blur_sigma);
/// The descriptor of the window of `blocks` x `blocks` blocks at block (bx, by) (row-major blocks).
Eigen::VectorXf windowVector(const hog::BlockGrid& grid, int bx, int by, int blocks);

/// One segment's best window.
struct SegmentScore {
  int segment_id = 0;
  float hog = -1e9f;      ///< best z over templates, positions and box scales
  int template_index = -1;   ///< the best template
  float box_scale = 1.0f;
  cv::Rect box;           ///< the window in frame pixels
  float shape = 0, colour = 0;
  float margin = 0;       ///< z minus the best z of the frame's other segments (see Combiner)
  bool network = false;   ///< scored with the network's evidence (else by the combiner without it)
  NetworkFeatures net;    ///< the network terms when `network`
  float probability = 0;  ///< the combiner's output
  double logit = -1e300;  ///< the same before the sigmoid (for the threshold)
  double threshold_logit = 0;  ///< the threshold of the combiner that scored it, as a logit
};

/// What the forest combiner sees of a scored segment (its window's aspect, not the segment box's).
SegmentDescription describe(const SegmentScore& score, const Segment& seg);

/// Scores the segments of a frame with a model.
class Scorer {
 public:
  /// Throws std::invalid_argument when the model has no combiner for `terms` (or, for network
  /// terms, no network term or no combiner of the same terms without them).
  Scorer(Model model, int terms = kAllTerms, int min_segment_side_px = 12);
  const Model& model() const { return model_; }
  /// The combiner of the terms; the one without the network's (fallback) when the terms have none.
  const Combiner& combiner() const { return combiner_; }
  const Combiner& fallback() const { return fallback_; }
  int terms() const { return terms_; }
  /// True when `evidence` is what the model's network term was trained on (its features string).
  bool scores(const NetworkEvidence& evidence) const;
  /// Every segment with a usable box (min side >= min_segment_side_px pixels after clipping) and at
  /// least the model's min_segment_points. With network terms and evidence the model scores, the
  /// segments the evidence covers are scored by combiner() and the others are not candidates (logit
  /// -1e300: the network looked at the bag-sized ones); without such evidence, all by fallback().
  std::vector<SegmentScore> score(const cv::Mat& color, const Segmentation& segmentation,
                                  const NetworkEvidence* evidence = nullptr) const;
  /// The best z of the templates for one box (the HOG term alone).
  SegmentScore hogTerm(const cv::Mat& color, const cv::Rect& box) const;
  /// Per segment id, the colour-bin histogram of its pixels (label image grid); used by training too.
  static std::vector<std::vector<int>> colourHistograms(const cv::Mat& color, const Segmentation& segmentation);

 private:
  Model model_;
  int terms_;
  int min_side_;
  Combiner combiner_, fallback_;
  hog::HogExtractor extractor_;
};

}  // namespace rgbd::whitened
