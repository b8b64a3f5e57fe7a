#pragma once
// The report's measure (section 4): a frame is correct when the centre of its
// best detection lies inside a labelled box; a sequence scores the fraction of
// its labelled frames that are correct. Plus average precision over every
// scored hypothesis (the report's future work), by the centre criterion per
// sequence (`ap`) and by PASCAL VOC's (IoU >= 0.5) per sequence and pooled
// over all sequences, with the precision/recall curve (`voc`). Per frame and
// method, the outcome of the best detection (found / false positive / missed /
// correct rejection, rgbd/detection_metrics.hpp) and the false positives per
// frame without a label. Builds Table 1.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rgbd/detection_metrics.hpp"
#include "rgbd/detection.hpp"

namespace rgbd {

/// One method's best detection on one scored frame: a row of frames.csv.
struct FrameRecord {
  std::string sequence;
  int frame = 0;                ///< index in its sequence (0-based)
  double timestamp = 0;         ///< capture time, seconds (the TUM timestamp)
  std::string method;           ///< row name, as in Table 1
  std::optional<cv::Rect> box;  ///< the best detection's box, pixels (none: no detection)
  float score = 0;              ///< its score (0 without a detection)
  FrameOutcome outcome = FrameOutcome::kCorrectRejection;
};

/// Outcomes of one method's best detection over some scored frames.
struct OutcomeCounts {
  int found = 0, false_positive = 0, missed = 0, correct_rejection = 0;
  int negative_frames = 0;          ///< frames without a label (in sequences that have labels.csv)
  int negative_false_positives = 0; ///< of those, frames where the method reported a best detection
  void add(FrameOutcome outcome, bool labelled);
  OutcomeCounts& operator+=(const OutcomeCounts& o);
  /// negative_false_positives / negative_frames; none when there is no frame without a label.
  std::optional<double> falsePositivesPerNegativeFrame() const;
};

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
  std::map<std::string, std::map<std::string, OutcomeCounts>> outcomes;  ///< method -> sequence -> counts
  std::vector<FrameRecord> records;  ///< sequence order, then frame, then row (Table 1 order)

  /// A row's outcome counts in one sequence (zeros when there are none).
  OutcomeCounts outcomesOf(const std::string& method, const std::string& sequence) const;
  /// A row's outcome counts summed over all sequences (zeros when the row has none).
  OutcomeCounts outcomesAll(const std::string& method) const;

  /// Mean fraction of a row over the sequences that have labelled frames (0 when none).
  double meanFraction(const std::string& method) const;
  /// Appends other's rows (same sequences, else std::invalid_argument) named name + suffix,
  /// their outcomes and frame records too (records re-sorted: sequence, frame, row).
  void addRows(const Table1& other, const std::string& suffix);

  /// {"sequences": [...], "methods": {m: {seq: fraction}}, "ap": {m: {seq: ap}}, "frames": {seq: {...}},
  ///  "mean": {m: mean fraction}, "modes": {m: mode},
  ///  "voc": {"iou", "positives", "ap": {m: {seq: ap}}, "ap_all": {m: ap}, "pr": {m: {"recall", "precision", "score"}}},
  ///  "outcomes": {m: {counts..., "false_positives_per_negative_frame", "sequences": {seq: {counts..., ...}}}}}
  /// (outcomeJson). The PR curves keep the points where recall grows (the corners AP is made of) and the last one.
  nlohmann::json toJson() const;
  /// Table 1, both APs, the frame counts, then the false positives per frame without a label and the outcomes.
  std::string toMarkdown() const;
  /// One line per row and sequence: method,mode,sequence,labelled_frames,frames,fraction,ap_centre,ap_voc
  std::string toCsv() const;
  /// frames.csv: sequence,timestamp,method,x,y,w,h,score,outcome, one line per record; box and score
  /// empty without a detection; timestamp in seconds with 6 decimals.
  std::string framesCsv() const;
};

/// Accumulates frames of sequences into Table 1.
class Table1Builder {
 public:
  explicit Table1Builder(std::vector<DetectionMethod> methods, double voc_iou = 0.5);
  /// `negatives_known`: the sequence has labels, so a frame without boxes shows no
  /// bag and its hypotheses count as false in the VOC numbers (else it is not scored).
  void beginSequence(const std::string& name, bool negatives_known = false);
  /// One frame: its detections (all methods), its labelled boxes (empty = unlabelled;
  /// such frames count in `frames` but not in the fractions) and its capture time
  /// (seconds, for the frame records). In a sequence with negatives_known, a frame
  /// without boxes is a negative frame: its outcome per method is a false positive
  /// or a correct rejection; in one without, it gets no outcome and no record.
  void addFrame(const DetectionList& detections, const std::vector<cv::Rect>& labels, double timestamp = 0);
  Table1 table() const;

 private:
  struct PerMethod {
    std::vector<std::pair<float, bool>> scored, voc;
    OutcomeCounts outcomes;  ///< found = the labelled frames that are correct (Table 1)
  };
  void addOutcomes(const DetectionList& list, const std::vector<cv::Rect>& labels, double timestamp);
  struct PerSequence {
    std::string name;
    bool negatives_known = false;
    int frames = 0, labelled = 0, positives = 0;
    std::map<DetectionMethod, PerMethod> methods;
  };
  std::vector<DetectionMethod> methods_;
  double voc_iou_;
  std::vector<PerSequence> sequences_;
  std::vector<FrameRecord> records_;
};

/// A row's outcome counts as JSON: {"found", "false_positive", "missed", "correct_rejection",
/// "negative_frames", "negative_false_positives", "false_positives_per_negative_frame" (null when
/// negative_frames is 0)}.
nlohmann::json outcomeJson(const OutcomeCounts& c);

}  // namespace rgbd
