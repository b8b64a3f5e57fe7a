#include "rgbd/detection_metrics.hpp"

#include <algorithm>

namespace rgbd {

double boxIou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  const double uni = static_cast<double>(a.area()) + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

bool centreInsideBox(const cv::Rect& box, const cv::Rect& label) {
  // Exact for any int box: the half is a multiple of 0.5 well within double's range.
  const double cx = box.x + box.width * 0.5, cy = box.y + box.height * 0.5;
  return cx >= label.x && cx < label.x + label.width && cy >= label.y && cy < label.y + label.height;
}

bool centreInside(const cv::Rect& box, const std::vector<cv::Rect>& labels) {
  return std::any_of(labels.begin(), labels.end(), [&](const cv::Rect& l) { return centreInsideBox(box, l); });
}

std::string outcomeName(FrameOutcome outcome) {
  switch (outcome) {
    case FrameOutcome::kFound: return "found";
    case FrameOutcome::kFalsePositive: return "false_positive";
    case FrameOutcome::kMissed: return "missed";
    case FrameOutcome::kCorrectRejection: return "correct_rejection";
  }
  return "unknown";
}

FrameOutcome classifyFrame(const std::optional<cv::Rect>& best, const std::vector<cv::Rect>& labels) {
  if (!best) return labels.empty() ? FrameOutcome::kCorrectRejection : FrameOutcome::kMissed;
  return centreInside(*best, labels) ? FrameOutcome::kFound : FrameOutcome::kFalsePositive;
}

}  // namespace rgbd
