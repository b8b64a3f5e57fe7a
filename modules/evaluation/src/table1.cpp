#include "rgbd/evaluation/table1.hpp"

#include <algorithm>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "rgbd/hog_detector/detector.hpp"

namespace rgbd {

namespace {
bool inside(const cv::Point2f& c, const cv::Rect& r) {
  return c.x >= r.x && c.x < r.x + r.width && c.y >= r.y && c.y < r.y + r.height;
}
cv::Point2f centreOf(const cv::Rect& b) { return {b.x + b.width * 0.5f, b.y + b.height * 0.5f}; }
}  // namespace

bool centreInside(const cv::Rect& box, const std::vector<cv::Rect>& labels) {
  const cv::Point2f c = centreOf(box);
  return std::any_of(labels.begin(), labels.end(), [&](const cv::Rect& r) { return inside(c, r); });
}

double averagePrecision(std::vector<std::pair<float, bool>> scored, int total_positives) {
  if (total_positives <= 0) return 0.0;
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<double> precision, recall;
  int tp = 0;
  for (size_t i = 0; i < scored.size(); ++i) {
    tp += scored[i].second ? 1 : 0;
    precision.push_back(static_cast<double>(tp) / (i + 1));
    recall.push_back(static_cast<double>(tp) / total_positives);
  }
  // All-point interpolation: precision made monotone from the right, summed over recall steps.
  for (size_t i = precision.size(); i-- > 1;) precision[i - 1] = std::max(precision[i - 1], precision[i]);
  double ap = 0.0, prev_recall = 0.0;
  for (size_t i = 0; i < precision.size(); ++i) {
    ap += (recall[i] - prev_recall) * precision[i];
    prev_recall = recall[i];
  }
  return ap;
}

Table1Builder::Table1Builder(std::vector<DetectionMethod> methods) : methods_(std::move(methods)) {}

void Table1Builder::beginSequence(const std::string& name) {
  PerSequence s;
  s.name = name;
  for (DetectionMethod m : methods_) s.methods[m];
  sequences_.push_back(std::move(s));
}

void Table1Builder::addFrame(const DetectionList& list, const std::vector<cv::Rect>& labels) {
  if (sequences_.empty()) throw std::logic_error("Table1Builder: beginSequence() first");
  PerSequence& s = sequences_.back();
  ++s.frames;
  if (labels.empty()) return;
  ++s.labelled;
  s.positives += static_cast<int>(labels.size());
  for (DetectionMethod m : methods_) {
    PerMethod& pm = s.methods[m];
    const int b = bestOf(list, m);
    if (b >= 0 && centreInside(list.detections[b].box, labels)) ++pm.correct;
    // Hypotheses best first claim the labelled boxes their centre falls in; the rest are false.
    std::vector<const Detection*> hyp;
    for (const Detection& d : list.detections)
      if (d.method == m) hyp.push_back(&d);
    std::stable_sort(hyp.begin(), hyp.end(), [](const Detection* a, const Detection* b) { return a->score > b->score; });
    std::vector<bool> claimed(labels.size(), false);
    for (const Detection* d : hyp) {
      bool tp = false;
      const cv::Point2f c = centreOf(d->box);
      for (size_t k = 0; k < labels.size(); ++k)
        if (!claimed[k] && inside(c, labels[k])) {
          claimed[k] = tp = true;
          break;
        }
      pm.scored.emplace_back(d->score, tp);
    }
  }
}

Table1 Table1Builder::table() const {
  Table1 t;
  for (DetectionMethod m : methods_) t.methods.push_back(methodName(m));
  for (const PerSequence& s : sequences_) {
    t.sequences.push_back(s.name);
    t.frames[s.name] = s.frames;
    t.labelled_frames[s.name] = s.labelled;
    for (DetectionMethod m : methods_) {
      const PerMethod& pm = s.methods.at(m);
      t.fraction[methodName(m)][s.name] = s.labelled > 0 ? static_cast<double>(pm.correct) / s.labelled : 0.0;
      t.ap[methodName(m)][s.name] = averagePrecision(pm.scored, s.positives);
    }
  }
  return t;
}

nlohmann::json Table1::toJson() const {
  nlohmann::json j;
  j["sequences"] = sequences;
  j["methods"] = nlohmann::json::object();
  j["ap"] = nlohmann::json::object();
  for (const std::string& m : methods) {
    j["methods"][m] = nlohmann::json::object();
    j["ap"][m] = nlohmann::json::object();
    for (const std::string& s : sequences) {
      j["methods"][m][s] = fraction.at(m).at(s);
      j["ap"][m][s] = ap.at(m).at(s);
    }
  }
  j["frames"] = nlohmann::json::object();
  for (const std::string& s : sequences) j["frames"][s] = {{"total", frames.at(s)}, {"labelled", labelled_frames.at(s)}};
  return j;
}

std::string Table1::toMarkdown() const {
  std::ostringstream o;
  o << "Fraction of labelled frames whose best detection's centre lies in a labelled box "
       "(ARL-TN-0474 Table 1 layout).\n\n| method |";
  for (const std::string& s : sequences) o << " " << s << " |";
  o << "\n|---|";
  for (size_t i = 0; i < sequences.size(); ++i) o << "---|";
  o << "\n";
  o << std::fixed << std::setprecision(2);
  for (const std::string& m : methods) {
    o << "| " << m << " |";
    for (const std::string& s : sequences) o << " " << fraction.at(m).at(s) << " |";
    o << "\n";
  }
  o << "\nAverage precision over every scored hypothesis (after NMS):\n\n| method |";
  for (const std::string& s : sequences) o << " " << s << " |";
  o << "\n|---|";
  for (size_t i = 0; i < sequences.size(); ++i) o << "---|";
  o << "\n";
  for (const std::string& m : methods) {
    o << "| " << m << " |";
    for (const std::string& s : sequences) o << " " << ap.at(m).at(s) << " |";
    o << "\n";
  }
  o << "\nFrames (labelled / total):";
  for (const std::string& s : sequences) o << " " << s << " " << labelled_frames.at(s) << "/" << frames.at(s) << ";";
  o << "\n";
  return o.str();
}

}  // namespace rgbd
