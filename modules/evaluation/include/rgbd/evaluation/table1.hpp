#pragma once
// The report's measure (section 4): a frame is correct when the centre of its
// best detection lies inside a labelled box; a sequence scores the fraction of
// its labelled frames that are correct. Plus average precision over every
// scored hypothesis (the report's future work). Builds Table 1.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rgbd/segmentation.hpp"

namespace rgbd {

/// True when the centre of `box` lies inside one of `labels` (pixel boxes, max exclusive).
bool centreInside(const cv::Rect& box, const std::vector<cv::Rect>& labels);

/// Average precision (all-point interpolated) of scored hypotheses; `positive`
/// says whether each one claimed a labelled box not claimed before; `total_positives`
/// is the number of labelled boxes. 0 when there are none.
double averagePrecision(std::vector<std::pair<float, bool>> scored, int total_positives);

struct Table1 {
  std::vector<std::string> sequences;
  std::vector<std::string> methods;  ///< row names, Table 1 order
  std::map<std::string, std::map<std::string, double>> fraction;  ///< method -> sequence -> fraction correct
  std::map<std::string, std::map<std::string, double>> ap;        ///< method -> sequence -> average precision
  std::map<std::string, int> labelled_frames, frames;             ///< sequence -> counts

  /// {"sequences": [...], "methods": {m: {seq: fraction}}, "ap": {m: {seq: ap}}, "frames": {seq: {...}}}
  nlohmann::json toJson() const;
  std::string toMarkdown() const;
};

/// Accumulates frames of sequences into Table 1.
class Table1Builder {
 public:
  explicit Table1Builder(std::vector<DetectionMethod> methods);
  void beginSequence(const std::string& name);
  /// One frame: its detections (all methods) and its labelled boxes (empty = unlabelled;
  /// such frames count in `frames` but not in the fractions).
  void addFrame(const DetectionList& detections, const std::vector<cv::Rect>& labels);
  Table1 table() const;

 private:
  struct PerMethod {
    int correct = 0;
    std::vector<std::pair<float, bool>> scored;
  };
  struct PerSequence {
    std::string name;
    int frames = 0, labelled = 0, positives = 0;
    std::map<DetectionMethod, PerMethod> methods;
  };
  std::vector<DetectionMethod> methods_;
  std::vector<PerSequence> sequences_;
};

}  // namespace rgbd
