#pragma once
// The report's measure (section 4): a frame is correct when the centre of its
// best detection lies inside a labelled box; a sequence scores the fraction of
// its labelled frames that are correct. Plus average precision over every
// scored hypothesis (the report's future work), by the centre criterion per
// sequence (`ap`) and by PASCAL VOC's (IoU >= 0.5) per sequence and pooled
// over all sequences, with the precision/recall curve (`voc`). Builds Table 1.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rgbd/segmentation.hpp"

namespace rgbd {

/// True when the centre of `box` lies inside one of `labels` (pixel boxes, max exclusive).
bool centreInside(const cv::Rect& box, const std::vector<cv::Rect>& labels);

/// Precision and recall after each hypothesis, best score first (ties keep input order).
struct PrCurve {
  std::vector<float> score;
  std::vector<double> precision, recall;
};
PrCurve precisionRecall(std::vector<std::pair<float, bool>> scored, int total_positives);
/// All-point interpolated AP of a curve (PASCAL VOC 2010+): precision made monotone
/// from the right, summed over the recall steps.
double averagePrecision(const PrCurve& curve);
/// Average precision (all-point interpolated) of scored hypotheses; `positive`
/// says whether each one claimed a labelled box not claimed before; `total_positives`
/// is the number of labelled boxes. 0 when there are none.
double averagePrecision(std::vector<std::pair<float, bool>> scored, int total_positives);

/// PASCAL VOC matching of one frame: hypotheses (any order) are taken best score
/// first; each claims the labelled box it overlaps most if that IoU >= min_iou and
/// the box is not claimed yet, else it is false. Returns (score, true) per hypothesis.
std::vector<std::pair<float, bool>> matchVoc(const std::vector<Detection>& hypotheses,
                                             const std::vector<cv::Rect>& labels, double min_iou = 0.5);

struct Table1 {
  std::vector<std::string> sequences;
  std::vector<std::string> methods;  ///< row names, Table 1 order
  std::map<std::string, std::map<std::string, double>> fraction;  ///< method -> sequence -> fraction correct
  std::map<std::string, std::map<std::string, double>> ap;        ///< method -> sequence -> AP, centre criterion
  std::map<std::string, int> labelled_frames, frames;             ///< sequence -> counts
  std::map<std::string, int> positives;                           ///< sequence -> labelled boxes
  std::map<std::string, std::string> mode;                        ///< row -> segmentation mode ("" = not said)
  double voc_iou = 0.5;
  std::map<std::string, std::map<std::string, double>> voc_ap;    ///< method -> sequence -> AP, IoU >= voc_iou
  std::map<std::string, double> voc_ap_all;                       ///< method -> AP pooled over all sequences
  std::map<std::string, PrCurve> voc_pr;                          ///< method -> pooled curve
  int voc_positives = 0;                                          ///< labelled boxes of all sequences

  /// Mean fraction of a row over the sequences that have labelled frames (0 when none).
  double meanFraction(const std::string& method) const;
  /// Appends other's rows (same sequences, else std::invalid_argument) named name + suffix.
  void addRows(const Table1& other, const std::string& suffix);

  /// {"sequences": [...], "methods": {m: {seq: fraction}}, "ap": {m: {seq: ap}}, "frames": {seq: {...}},
  ///  "mean": {m: mean fraction}, "modes": {m: mode},
  ///  "voc": {"iou", "positives", "ap": {m: {seq: ap}}, "ap_all": {m: ap}, "pr": {m: {"recall", "precision", "score"}}}}
  /// The PR curves keep the points where recall grows (the corners AP is made of) and the last one.
  nlohmann::json toJson() const;
  std::string toMarkdown() const;
  /// One line per row and sequence: method,mode,sequence,labelled_frames,frames,fraction,ap_centre,ap_voc
  std::string toCsv() const;
};

/// Accumulates frames of sequences into Table 1.
class Table1Builder {
 public:
  explicit Table1Builder(std::vector<DetectionMethod> methods, double voc_iou = 0.5);
  /// `negatives_known`: the sequence has labels, so a frame without boxes shows no
  /// bag and its hypotheses count as false in the VOC numbers (else it is not scored).
  void beginSequence(const std::string& name, bool negatives_known = false);
  /// One frame: its detections (all methods) and its labelled boxes (empty = unlabelled;
  /// such frames count in `frames` but not in the fractions).
  void addFrame(const DetectionList& detections, const std::vector<cv::Rect>& labels);
  Table1 table() const;

 private:
  struct PerMethod {
    int correct = 0;
    std::vector<std::pair<float, bool>> scored, voc;
  };
  struct PerSequence {
    std::string name;
    bool negatives_known = false;
    int frames = 0, labelled = 0, positives = 0;
    std::map<DetectionMethod, PerMethod> methods;
  };
  std::vector<DetectionMethod> methods_;
  double voc_iou_;
  std::vector<PerSequence> sequences_;
};

}  // namespace rgbd
