#pragma once
// Detection metrics shared by the evaluators and the trainer: box overlap, the
// report's centre criterion (ARL-TN-0474 section 4, Table 1) and the outcome of
// one frame for one method. Boxes are frame pixels, cv::Rect convention: x, y is
// the top-left pixel, x + width and y + height are exclusive.
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace rgbd {

/// Intersection over union of two boxes, in [0, 1]; 0 when neither has an area.
double boxIou(const cv::Rect& a, const cv::Rect& b);

/// True when the centre of `box` (x + width / 2, y + height / 2, in pixels, not
/// rounded) lies inside `label` (max exclusive).
bool centreInsideBox(const cv::Rect& box, const cv::Rect& label);
/// True when the centre of `box` lies inside one of `labels` (Table 1's criterion).
bool centreInside(const cv::Rect& box, const std::vector<cv::Rect>& labels);

/// What one method's best detection did on one frame of a labelled sequence.
enum class FrameOutcome {
  kFound,             ///< labelled frame; the best detection's centre is inside a labelled box
  kFalsePositive,     ///< a best detection outside every labelled box (frame without a label, or wrong place)
  kMissed,            ///< labelled frame; no detection at all
  kCorrectRejection,  ///< frame without a label; no detection
};

/// "found", "false_positive", "missed", "correct_rejection" (frames.csv's outcome column).
std::string outcomeName(FrameOutcome outcome);

/// The outcome of a frame: `best` is the method's best detection's box (none
/// when it reported nothing), `labels` the frame's labelled boxes (empty = the
/// frame shows no object; only meaningful in a sequence that has labels).
FrameOutcome classifyFrame(const std::optional<cv::Rect>& best, const std::vector<cv::Rect>& labels);

}  // namespace rgbd
