// The whitened-hog model and its terms: term lists, the per-term likelihood ratios, the
// combiner, the frame margin, and the model file (JSON).
#include "rgbd/hog_detector/whitened.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "rgbd/compression.hpp"

namespace rgbd::whitened {

using hog::kBlockLength;

int parseTerms(const std::string& list) {
  int bits = 0;
  std::stringstream ss(list);
  std::string t;
  while (std::getline(ss, t, ',')) {
    if (t == "hog") bits |= kHogTerm;
    else if (t == "shape") bits |= kShapeTerm;
    else if (t == "colour" || t == "color") bits |= kColourTerm;
    else if (t == "all") bits |= kAllTerms;
    else if (t == "net-scores") bits |= kNetScoresTerm;
    else if (t == "net-embedding") bits |= kNetEmbeddingTerm;
    else if (t == "network") bits |= kNetworkTerms;
    else if (!t.empty())
      throw std::invalid_argument("unknown whitened-hog term '" + t +
                                  "' (use hog, shape, colour, net-scores, net-embedding)");
  }
  if (bits == 0) throw std::invalid_argument("whitened-hog: no term selected (use hog, shape, colour, net-scores, net-embedding)");
  return bits;
}

std::string termsName(int terms) {
  std::string s;
  for (const auto& [bit, name] : {std::pair<int, const char*>{kHogTerm, "hog"}, {kShapeTerm, "shape"},
                                  {kColourTerm, "colour"}, {kNetScoresTerm, "net-scores"},
                                  {kNetEmbeddingTerm, "net-embedding"}})
    if (terms & bit) s += std::string(s.empty() ? "" : ",") + name;
  return s;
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

double Combiner::logit(double hog, double shape, double colour, double margin, const NetworkFeatures& net) const {
  double t = bias + margin_weight * margin;
  if (terms & kHogTerm) t += weights[0] * hog;
  if (terms & kShapeTerm) t += weights[1] * shape;
  if (terms & kColourTerm) t += weights[2] * colour;
  if (terms & kNetEmbeddingTerm) t += network_weights[0] * net.embedding;
  if (terms & kNetScoresTerm)
    t += network_weights[1] * net.backpack + network_weights[2] * net.handbag + network_weights[3] * net.suitcase;
  return t;
}

double Combiner::probability(double hog, double shape, double colour, double margin, const NetworkFeatures& net) const {
  return 1.0 / (1.0 + std::exp(-logit(hog, shape, colour, margin, net)));
}

double NetworkTerm::embeddingLogit(const std::vector<float>& e) const {
  if (e.size() != weights.size()) return 0.0;
  double t = bias;
  for (size_t i = 0; i < e.size(); ++i) t += weights[i] * ((e[i] - mean[i]) / scale[i]);
  return t;
}

double NetworkTerm::scoreLogit(float p) {
  const double q = std::clamp(static_cast<double>(p), 1e-4, 1.0 - 1e-4);
  return std::log(q / (1.0 - q));
}

NetworkFeatures NetworkTerm::featuresOf(const SegmentEvidence& e) const {
  return {embeddingLogit(e.embedding), scoreLogit(e.backpack), scoreLogit(e.handbag), scoreLogit(e.suitcase)};
}

double logitOf(double p) {
  if (!(p > 0)) return -std::numeric_limits<double>::infinity();
  if (!(p < 1)) return std::numeric_limits<double>::infinity();
  return std::log(p / (1.0 - p));
}

double forestLogit(double p) { return logitOf(std::clamp(p, 1e-6, 1.0 - 1e-6)); }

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

// A forest's OpenCV text is ~300 bytes a node; zlib makes it ~8 times smaller.
nlohmann::json packText(const std::string& text) {
  const auto z = zlibCompress(reinterpret_cast<const uint8_t*>(text.data()), text.size(), 9);
  return {{"encoding", "zlib+base64"}, {"bytes", text.size()}, {"data", base64Encode(z)}};
}

std::string unpackText(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object() || j.value("encoding", "") != "zlib+base64") bad(file, "forest must be zlib+base64 encoded");
  try {
    const auto z = base64Decode(key(j, "data", file).get<std::string>());
    const auto bytes = zlibDecompress(z.data(), z.size(), key(j, "bytes", file).get<size_t>());
    return std::string(bytes.begin(), bytes.end());
  } catch (const CodecError& e) {
    bad(file, std::string("forest: ") + e.what());
  }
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
  j["min_segment_points"] = min_segment_points;
  j["background"]["mean"] = vec(background_mean);
  j["background"]["cov0"] = std::vector<double>(background_cov0.data(), background_cov0.data() + background_cov0.size());
  for (const Template& t : templates)
    j["templates"].push_back({{"name", t.name}, {"offset", t.offset}, {"norm", t.norm}, {"examples", t.examples},
                              {"w", vecf(t.w)}});
  for (const GaussianRatio& g : shape)
    j["shape"].push_back({{"feature", g.feature}, {"pos_mean", g.pos_mean}, {"pos_sd", g.pos_sd},
                          {"neg_mean", g.neg_mean}, {"neg_sd", g.neg_sd}, {"clamp", g.clamp}});
  j["colour_llr"] = colour_llr;
  for (const Combiner& c : combiners) {
    nlohmann::json cj = {{"terms", termsName(c.terms)}, {"weights", c.weights}, {"bias", c.bias},
                         {"margin_weight", c.margin_weight}, {"threshold", c.threshold},
                         {"train_recall", c.train_recall}, {"train_fp_per_frame", c.train_fp_per_frame}};
    if (c.terms & kNetworkTerms) cj["network_weights"] = c.network_weights;
    if (!c.forest.empty()) cj["forest"] = packText(c.forest.toText());
    j["combiners"].push_back(std::move(cj));
  }
  if (default_terms != kAllTerms) j["default_terms"] = termsName(default_terms);
  if (!network.empty())
    j["network"] = {{"features", network.features}, {"mean", network.mean}, {"scale", network.scale},
                    {"weights", network.weights}, {"bias", network.bias}};
  j["training"] = training;
  return j;
}

namespace {

Template templateFromJson(const nlohmann::json& t, int descriptor_length, const std::string& file) {
  Template tp;
  tp.name = key(t, "name", file).get<std::string>();
  tp.offset = key(t, "offset", file).get<float>();
  tp.norm = key(t, "norm", file).get<float>();
  tp.examples = t.value("examples", 1);
  const auto w = key(t, "w", file).get<std::vector<float>>();
  if (static_cast<int>(w.size()) != descriptor_length)
    bad(file, "template '" + tp.name + "' has " + std::to_string(w.size()) + " weights, the window needs " +
                  std::to_string(descriptor_length));
  if (!(tp.norm > 0) || !std::isfinite(tp.offset)) bad(file, "template '" + tp.name + "' has a bad norm or offset");
  tp.w = Eigen::Map<const Eigen::VectorXf>(w.data(), static_cast<Eigen::Index>(w.size()));
  if (!tp.w.allFinite()) bad(file, "template '" + tp.name + "' has non-finite weights");
  return tp;
}

GaussianRatio shapeFromJson(const nlohmann::json& g, const std::string& file) {
  GaussianRatio r;
  r.feature = key(g, "feature", file).get<std::string>();
  r.pos_mean = key(g, "pos_mean", file).get<double>();
  r.pos_sd = key(g, "pos_sd", file).get<double>();
  r.neg_mean = key(g, "neg_mean", file).get<double>();
  r.neg_sd = key(g, "neg_sd", file).get<double>();
  r.clamp = g.value("clamp", 5.0);
  if (!(r.pos_sd > 0) || !(r.neg_sd > 0)) bad(file, "shape feature '" + r.feature + "' has a standard deviation <= 0");
  return r;
}

Combiner combinerFromJson(const nlohmann::json& c, const std::string& file) {
  Combiner cb;
  cb.terms = parseTerms(key(c, "terms", file).get<std::string>());
  cb.weights = key(c, "weights", file).get<std::array<double, 3>>();
  if (cb.terms & kNetworkTerms) cb.network_weights = key(c, "network_weights", file).get<std::array<double, 4>>();
  for (double w : cb.network_weights)
    if (!std::isfinite(w)) bad(file, "network_weights must be finite");
  cb.bias = key(c, "bias", file).get<double>();
  cb.threshold = key(c, "threshold", file).get<double>();
  cb.margin_weight = c.value("margin_weight", 0.0);  // absent in models before the margin term
  if (!std::isfinite(cb.margin_weight)) bad(file, "margin_weight must be finite");
  cb.train_recall = c.value("train_recall", 0.0);
  cb.train_fp_per_frame = c.value("train_fp_per_frame", 0.0);
  if (c.contains("forest"))  // absent in logistic models
    cb.forest = SegmentForest::fromText(unpackText(c.at("forest"), file),
                                        static_cast<int>(forestInput(cb.terms, {}).size()), file);
  return cb;
}

NetworkTerm networkFromJson(const nlohmann::json& n, const std::string& file) {
  NetworkTerm t;
  t.features = key(n, "features", file).get<std::string>();
  t.mean = key(n, "mean", file).get<std::vector<float>>();
  t.scale = key(n, "scale", file).get<std::vector<float>>();
  t.weights = key(n, "weights", file).get<std::vector<float>>();
  t.bias = key(n, "bias", file).get<double>();
  if (t.features.empty()) bad(file, "network.features is empty");
  if (t.mean.size() != t.weights.size() || t.scale.size() != t.weights.size())
    bad(file, "network mean, scale and weights differ in length");
  for (size_t i = 0; i < t.weights.size(); ++i)
    if (!std::isfinite(t.mean[i]) || !(t.scale[i] > 0) || !std::isfinite(t.weights[i]))
      bad(file, "network term has a non-finite value or a scale <= 0");
  if (!std::isfinite(t.bias)) bad(file, "network bias must be finite");
  return t;
}

// The window geometry and the background statistics.
void windowAndBackgroundFromJson(const nlohmann::json& j, const std::string& file, Model& m) {
  m.window_cells = key(j, "window_cells", file).get<int>();
  m.margin_cells = key(j, "margin_cells", file).get<int>();
  m.box_scales = key(j, "box_scales", file).get<std::vector<double>>();
  m.lambda = key(j, "lambda", file).get<double>();
  m.blur_sigma = j.value("blur_sigma", 0.0);  // absent in models before the blur
  if (!(m.blur_sigma >= 0 && m.blur_sigma <= 8)) bad(file, "blur_sigma must be in [0, 8] pixels");
  m.min_segment_points = j.value("min_segment_points", 0);  // absent in models before it
  if (m.min_segment_points < 0) bad(file, "min_segment_points must be >= 0");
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
}

}  // namespace

Model Model::fromJson(const nlohmann::json& j, const std::string& file) {
  Model m;
  try {
    if (!j.is_object() || j.value("format", "") != "rgbd-whitened-hog-model")
      bad(file, "not a whitened-hog model (format must be 'rgbd-whitened-hog-model')");
    if (j.value("version", 0) != 1) bad(file, "unsupported version (this build reads version 1)");
    windowAndBackgroundFromJson(j, file, m);
    const auto& ts = key(j, "templates", file);
    if (!ts.is_array() || ts.empty()) bad(file, "no templates");
    for (const auto& t : ts) m.templates.push_back(templateFromJson(t, m.descriptorLength(), file));
    const auto& sh = key(j, "shape", file);
    if (!sh.is_array() || sh.size() != 4) bad(file, "shape must list 4 features");
    for (const auto& g : sh) m.shape.push_back(shapeFromJson(g, file));
    m.colour_llr = key(j, "colour_llr", file).get<std::vector<double>>();
    if (m.colour_llr.size() != static_cast<size_t>(kColourBins))
      bad(file, "colour_llr must have " + std::to_string(kColourBins) + " values");
    for (const auto& c : key(j, "combiners", file)) m.combiners.push_back(combinerFromJson(c, file));
    if (m.combiners.empty()) bad(file, "no combiners");
    if (j.contains("network")) m.network = networkFromJson(j.at("network"), file);
    if (j.contains("default_terms")) {
      m.default_terms = parseTerms(j.at("default_terms").get<std::string>());
      m.combiner(m.default_terms);  // throws (named below) when it has no combiner
    }
    for (const Combiner& c : m.combiners)
      if ((c.terms & kNetworkTerms) && m.network.empty())
        bad(file, "combiner '" + termsName(c.terms) + "' has network terms but the model has no network");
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

}  // namespace rgbd::whitened
