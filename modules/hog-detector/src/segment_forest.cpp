#include "rgbd/hog_detector/segment_forest.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rgbd/hog_detector/whitened.hpp"

namespace rgbd::whitened {

std::vector<float> forestInput(int terms, const SegmentDescription& d) {
  std::vector<float> v;
  v.reserve(14);
  auto put = [&v](double x) { v.push_back(static_cast<float>(x)); };
  if (terms & kHogTerm) put(d.z), put(d.margin);
  if (terms & kShapeTerm) {
    put(d.shape[0]), put(d.shape[1]), put(d.shape[2]);
    const bool plane = std::isfinite(d.shape[3]);
    put(plane ? d.shape[3] : -1.0), put(plane ? 1.0 : 0.0);
    put(std::log(std::max(1, d.points))), put(d.depth_m), put(std::log(std::max(d.radius_m, 0.005)));
    put(std::log(std::clamp(d.aspect, 0.01, 100.0)));
  }
  if (terms & kColourTerm) put(d.lab[0]), put(d.lab[1]), put(d.lab[2]);
  return v;
}

SegmentForest SegmentForest::train(const cv::Mat& x, const cv::Mat& y, const cv::Mat& w, const ForestOptions& options) {
  if (x.empty() || x.type() != CV_32F || y.type() != CV_32F || w.type() != CV_32F || y.rows != x.rows ||
      w.rows != x.rows || y.cols != 1 || w.cols != 1)
    throw std::invalid_argument("SegmentForest::train: x must be CV_32F rows with one CV_32F target and weight each");
  if (options.trees < 1 || options.max_depth < 1 || options.min_leaf < 1)
    throw std::invalid_argument("SegmentForest::train: trees, max_depth and min_leaf must be >= 1");
  // Every input and the response are ordered (numbers): a regression forest, whose mean leaf
  // is a probability when the targets are 0 and 1.
  cv::Mat var_type(1, x.cols + 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
  auto data = cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y, cv::noArray(), cv::noArray(), w, var_type);
  SegmentForest f;
  f.trees_ = cv::ml::RTrees::create();
  f.trees_->setMaxDepth(options.max_depth);
  f.trees_->setMinSampleCount(options.min_leaf);
  f.trees_->setRegressionAccuracy(0);
  f.trees_->setUseSurrogates(false);
  f.trees_->setCVFolds(0);
  f.trees_->setActiveVarCount(0);  // sqrt(inputs) candidates a split
  f.trees_->setCalculateVarImportance(false);
  f.trees_->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, options.trees, 0));
  // RTrees draws its bootstrap samples from the thread's RNG: seeded for a deterministic forest,
  // and given back as it was.
  const uint64_t caller_state = cv::theRNG().state;
  cv::theRNG().state = 0x5eed;
  const bool trained = f.trees_->train(data);
  cv::theRNG().state = caller_state;
  if (!trained) throw std::runtime_error("SegmentForest::train: OpenCV's RTrees did not train");
  f.inputs_ = x.cols;
  return f;
}

double SegmentForest::predict(const std::vector<float>& input) const {
  if (empty()) throw std::logic_error("SegmentForest::predict on an empty forest");
  if (static_cast<int>(input.size()) != inputs_)
    throw std::invalid_argument("SegmentForest::predict: " + std::to_string(input.size()) + " inputs, the forest has " +
                                std::to_string(inputs_));
  const cv::Mat row(1, inputs_, CV_32F, const_cast<float*>(input.data()));
  return std::clamp(static_cast<double>(trees_->predict(row)), 0.0, 1.0);
}

std::string SegmentForest::toText() const {
  if (empty()) return {};
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "forest" << "{";
  trees_->write(fs);
  fs << "}";
  return fs.releaseAndGetString();
}

SegmentForest SegmentForest::fromText(const std::string& text, int inputs, const std::string& file) {
  SegmentForest f;
  try {
    f.trees_ = cv::Algorithm::loadFromString<cv::ml::RTrees>(text, "forest");
  } catch (const cv::Exception& e) {
    throw std::runtime_error("model '" + file + "': the forest cannot be read (" + e.err + ")");
  }
  if (f.trees_.empty() || !f.trees_->isTrained())
    throw std::runtime_error("model '" + file + "': the forest cannot be read");
  if (f.trees_->getVarCount() != inputs)
    throw std::runtime_error("model '" + file + "': the forest has " + std::to_string(f.trees_->getVarCount()) +
                             " inputs, its terms give " + std::to_string(inputs));
  f.inputs_ = inputs;
  return f;
}

}  // namespace rgbd::whitened
