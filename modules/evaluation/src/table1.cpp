#include "rgbd/evaluation/table1.hpp"

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "rgbd/hog_detector/detector.hpp"

namespace rgbd {

namespace {

std::vector<const Detection*> ofMethodBestFirst(const DetectionList& list, DetectionMethod m) {
  std::vector<const Detection*> hyp;
  for (const Detection& d : list.detections)
    if (d.method == m) hyp.push_back(&d);
  std::stable_sort(hyp.begin(), hyp.end(), [](const Detection* a, const Detection* b) { return a->score > b->score; });
  return hyp;
}

// CSV fields with a comma or quote are quoted (row names are free text).
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void markdownHeader(std::ostream& o, const std::vector<std::string>& sequences, const char* last) {
  o << "| method |";
  for (const std::string& s : sequences) o << " " << s << " |";
  o << " " << last << " |\n|---|";
  for (size_t i = 0; i <= sequences.size(); ++i) o << "---|";
  o << "\n";
}

// The false positives per frame without a label ("-" when there is none), two decimals.
void fpCell(std::ostream& o, const OutcomeCounts& c) {
  const std::optional<double> v = c.falsePositivesPerNegativeFrame();
  if (v) {
    o << " " << *v << " |";
  } else {
    o << " - |";
  }
}

std::string outcomesMarkdown(const Table1& t) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << "\nFalse positives per frame without a label (frames of a sequence with labels.csv and no box there, "
       "on which the method reported a best detection; \"-\" where there is no such frame):\n\n";
  markdownHeader(o, t.sequences, "all");
  for (const std::string& m : t.methods) {
    o << "| " << m << " |";
    for (const std::string& s : t.sequences) fpCell(o, t.outcomesOf(m, s));
    fpCell(o, t.outcomesAll(m));
    o << "\n";
  }
  o << "\nOutcomes of the best detection over all scored frames:\n\n"
       "| method | found | false positive | missed | correct rejection | frames without a label | "
       "false positives on them | per frame without a label |\n|---|---|---|---|---|---|---|---|\n";
  for (const std::string& m : t.methods) {
    const OutcomeCounts c = t.outcomesAll(m);
    o << "| " << m << " | " << c.found << " | " << c.false_positive << " | " << c.missed << " | "
      << c.correct_rejection << " | " << c.negative_frames << " | " << c.negative_false_positives << " |";
    fpCell(o, c);
    o << "\n";
  }
  return o.str();
}

}  // namespace

void OutcomeCounts::add(FrameOutcome outcome, bool labelled) {
  switch (outcome) {
    case FrameOutcome::kFound: ++found; break;
    case FrameOutcome::kFalsePositive: ++false_positive; break;
    case FrameOutcome::kMissed: ++missed; break;
    case FrameOutcome::kCorrectRejection: ++correct_rejection; break;
  }
  if (labelled) return;
  ++negative_frames;
  if (outcome == FrameOutcome::kFalsePositive) ++negative_false_positives;
}

OutcomeCounts& OutcomeCounts::operator+=(const OutcomeCounts& o) {
  found += o.found;
  false_positive += o.false_positive;
  missed += o.missed;
  correct_rejection += o.correct_rejection;
  negative_frames += o.negative_frames;
  negative_false_positives += o.negative_false_positives;
  return *this;
}

std::optional<double> OutcomeCounts::falsePositivesPerNegativeFrame() const {
  if (negative_frames == 0) return std::nullopt;
  return static_cast<double>(negative_false_positives) / negative_frames;
}

nlohmann::json outcomeJson(const OutcomeCounts& c) {
  nlohmann::json j = {{"found", c.found},
                      {"false_positive", c.false_positive},
                      {"missed", c.missed},
                      {"correct_rejection", c.correct_rejection},
                      {"negative_frames", c.negative_frames},
                      {"negative_false_positives", c.negative_false_positives}};
  const std::optional<double> fp = c.falsePositivesPerNegativeFrame();
  j["false_positives_per_negative_frame"] = fp ? nlohmann::json(*fp) : nlohmann::json(nullptr);
  return j;
}

PrCurve precisionRecall(std::vector<std::pair<float, bool>> scored, int total_positives) {
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  PrCurve c;
  int tp = 0;
  for (size_t i = 0; i < scored.size(); ++i) {
    tp += scored[i].second ? 1 : 0;
    c.score.push_back(scored[i].first);
    c.precision.push_back(static_cast<double>(tp) / (i + 1));
    c.recall.push_back(total_positives > 0 ? static_cast<double>(tp) / total_positives : 0.0);
  }
  return c;
}

double averagePrecision(const PrCurve& c) {
  std::vector<double> precision = c.precision;
  for (size_t i = precision.size(); i-- > 1;) precision[i - 1] = std::max(precision[i - 1], precision[i]);
  double ap = 0.0, prev_recall = 0.0;
  for (size_t i = 0; i < precision.size(); ++i) {
    ap += (c.recall[i] - prev_recall) * precision[i];
    prev_recall = c.recall[i];
  }
  return ap;
}

double averagePrecision(std::vector<std::pair<float, bool>> scored, int total_positives) {
  if (total_positives <= 0) return 0.0;
  return averagePrecision(precisionRecall(std::move(scored), total_positives));
}

std::vector<std::pair<float, bool>> matchVoc(const std::vector<Detection>& hypotheses,
                                             const std::vector<cv::Rect>& labels, double min_iou) {
  std::vector<size_t> order(hypotheses.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return hypotheses[a].score > hypotheses[b].score; });
  std::vector<bool> claimed(labels.size(), false);
  std::vector<std::pair<float, bool>> out;
  for (size_t i : order) {
    const Detection& d = hypotheses[i];
    double best = 0.0;
    int k_best = -1;
    for (size_t k = 0; k < labels.size(); ++k) {
      const double o = boxIou(d.box, labels[k]);
      if (o > best) best = o, k_best = static_cast<int>(k);
    }
    // VOC: the most-overlapped box decides; if it is taken, the hypothesis is a duplicate (false).
    const bool tp = k_best >= 0 && best >= min_iou && !claimed[k_best];
    if (tp) claimed[k_best] = true;
    out.emplace_back(d.score, tp);
  }
  return out;
}

Table1Builder::Table1Builder(std::vector<DetectionMethod> methods, double voc_iou)
    : methods_(std::move(methods)), voc_iou_(voc_iou) {}

void Table1Builder::beginSequence(const std::string& name, bool negatives_known) {
  PerSequence s;
  s.name = name;
  s.negatives_known = negatives_known;
  for (DetectionMethod m : methods_) s.methods[m];
  sequences_.push_back(std::move(s));
}

void Table1Builder::addOutcomes(const DetectionList& list, const std::vector<cv::Rect>& labels, double timestamp) {
  PerSequence& s = sequences_.back();
  for (DetectionMethod m : methods_) {
    FrameRecord r;
    r.sequence = s.name;
    r.frame = s.frames - 1;
    r.timestamp = timestamp;
    r.method = methodName(m);
    const int b = bestOf(list, m);
    if (b >= 0) r.box = list.detections[b].box, r.score = list.detections[b].score;
    r.outcome = classifyFrame(r.box, labels);
    s.methods[m].outcomes.add(r.outcome, !labels.empty());
    records_.push_back(std::move(r));
  }
}

void Table1Builder::addFrame(const DetectionList& list, const std::vector<cv::Rect>& labels, double timestamp) {
  if (sequences_.empty()) throw std::logic_error("Table1Builder: beginSequence() first");
  PerSequence& s = sequences_.back();
  ++s.frames;
  if (labels.empty() && !s.negatives_known) return;
  addOutcomes(list, labels, timestamp);
  for (DetectionMethod m : methods_) {
    std::vector<Detection> own;
    for (const Detection& d : list.detections)
      if (d.method == m) own.push_back(d);
    const auto voc = matchVoc(own, labels, voc_iou_);
    auto& pm = s.methods[m].voc;
    pm.insert(pm.end(), voc.begin(), voc.end());
  }
  if (labels.empty()) return;
  ++s.labelled;
  s.positives += static_cast<int>(labels.size());
  for (DetectionMethod m : methods_) {
    PerMethod& pm = s.methods[m];
    // Hypotheses best first claim the labelled boxes their centre falls in; the rest are false.
    std::vector<bool> claimed(labels.size(), false);
    for (const Detection* d : ofMethodBestFirst(list, m)) {
      bool tp = false;
      for (size_t k = 0; k < labels.size(); ++k)
        if (!claimed[k] && centreInsideBox(d->box, labels[k])) {
          claimed[k] = tp = true;
          break;
        }
      pm.scored.emplace_back(d->score, tp);
    }
  }
}

Table1 Table1Builder::table() const {
  Table1 t;
  t.voc_iou = voc_iou_;
  for (DetectionMethod m : methods_) t.methods.push_back(methodName(m));
  std::map<DetectionMethod, std::vector<std::pair<float, bool>>> pooled;
  for (const PerSequence& s : sequences_) {
    t.sequences.push_back(s.name);
    t.frames[s.name] = s.frames;
    t.labelled_frames[s.name] = s.labelled;
    t.positives[s.name] = s.positives;
    t.voc_positives += s.positives;
    for (DetectionMethod m : methods_) {
      const PerMethod& pm = s.methods.at(m);
      const std::string name = methodName(m);
      t.fraction[name][s.name] = s.labelled > 0 ? static_cast<double>(pm.outcomes.found) / s.labelled : 0.0;
      t.ap[name][s.name] = averagePrecision(pm.scored, s.positives);
      t.voc_ap[name][s.name] = averagePrecision(pm.voc, s.positives);
      t.outcomes[name][s.name] = pm.outcomes;
      pooled[m].insert(pooled[m].end(), pm.voc.begin(), pm.voc.end());
    }
  }
  for (DetectionMethod m : methods_) {
    const std::string name = methodName(m);
    t.voc_pr[name] = precisionRecall(pooled[m], t.voc_positives);
    t.voc_ap_all[name] = t.voc_positives > 0 ? averagePrecision(t.voc_pr[name]) : 0.0;
  }
  t.records = records_;
  return t;
}

OutcomeCounts Table1::outcomesOf(const std::string& m, const std::string& seq) const {
  const auto it = outcomes.find(m);
  if (it == outcomes.end()) return {};
  const auto c = it->second.find(seq);
  return c == it->second.end() ? OutcomeCounts{} : c->second;
}

OutcomeCounts Table1::outcomesAll(const std::string& m) const {
  OutcomeCounts all;
  const auto it = outcomes.find(m);
  if (it != outcomes.end())
    for (const auto& [seq, c] : it->second) all += c;
  return all;
}

double Table1::meanFraction(const std::string& m) const {
  double sum = 0;
  int n = 0;
  for (const std::string& s : sequences)
    if (labelled_frames.at(s) > 0) sum += fraction.at(m).at(s), ++n;
  return n > 0 ? sum / n : 0.0;
}

void Table1::addRows(const Table1& other, const std::string& suffix) {
  if (other.sequences != sequences) throw std::invalid_argument("Table1::addRows: the tables have other sequences");
  for (const std::string& m : other.methods) {
    const std::string name = m + suffix;
    if (std::find(methods.begin(), methods.end(), name) != methods.end())
      throw std::invalid_argument("Table1::addRows: row '" + name + "' exists");
    methods.push_back(name);
    fraction[name] = other.fraction.at(m);
    ap[name] = other.ap.at(m);
    voc_ap[name] = other.voc_ap.at(m);
    voc_ap_all[name] = other.voc_ap_all.at(m);
    voc_pr[name] = other.voc_pr.at(m);
    mode[name] = other.mode.count(m) ? other.mode.at(m) : "";
    if (other.outcomes.count(m)) outcomes[name] = other.outcomes.at(m);
  }
  for (FrameRecord r : other.records) {
    r.method += suffix;
    records.push_back(std::move(r));
  }
  // One frame's rows together, in Table 1's row order.
  auto index = [](const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) - v.begin();
  };
  std::stable_sort(records.begin(), records.end(), [&](const FrameRecord& a, const FrameRecord& b) {
    return std::make_tuple(index(sequences, a.sequence), a.frame, index(methods, a.method)) <
           std::make_tuple(index(sequences, b.sequence), b.frame, index(methods, b.method));
  });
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
  j["mean"] = nlohmann::json::object();
  j["modes"] = nlohmann::json::object();
  for (const std::string& m : methods) {
    j["mean"][m] = meanFraction(m);
    j["modes"][m] = mode.count(m) ? mode.at(m) : "";
  }
  nlohmann::json voc = {{"iou", voc_iou}, {"positives", voc_positives}};
  voc["ap"] = nlohmann::json::object();
  voc["ap_all"] = nlohmann::json::object();
  voc["pr"] = nlohmann::json::object();
  for (const std::string& m : methods) {
    voc["ap"][m] = nlohmann::json::object();
    for (const std::string& s : sequences) voc["ap"][m][s] = voc_ap.at(m).at(s);
    voc["ap_all"][m] = voc_ap_all.at(m);
    const PrCurve& c = voc_pr.at(m);
    nlohmann::json r = nlohmann::json::array(), p = nlohmann::json::array(), sc = nlohmann::json::array();
    for (size_t i = 0; i < c.recall.size(); ++i) {
      const bool step = i == 0 ? c.recall[i] > 0 : c.recall[i] > c.recall[i - 1];
      if (step || i + 1 == c.recall.size()) r.push_back(c.recall[i]), p.push_back(c.precision[i]), sc.push_back(c.score[i]);
    }
    voc["pr"][m] = {{"recall", r}, {"precision", p}, {"score", sc}, {"hypotheses", c.recall.size()}};
  }
  j["voc"] = voc;
  j["outcomes"] = nlohmann::json::object();
  for (const std::string& m : methods) {
    nlohmann::json o = outcomeJson(outcomesAll(m));
    o["sequences"] = nlohmann::json::object();
    if (outcomes.count(m))
      for (const auto& [seq, c] : outcomes.at(m)) o["sequences"][seq] = outcomeJson(c);
    j["outcomes"][m] = o;
  }
  return j;
}

std::string Table1::toMarkdown() const {
  std::ostringstream o;
  auto header = [&](const char* last) { markdownHeader(o, sequences, last); };
  // A sequence without a labelled frame (seg13-empty) has no fraction or AP: "-", not 0.
  auto cell = [&](const std::map<std::string, std::map<std::string, double>>& table, const std::string& m,
                  const std::string& s) {
    if (labelled_frames.at(s) > 0) {
      o << " " << table.at(m).at(s) << " |";
    } else {
      o << " - |";
    }
  };
  o << "Fraction of labelled frames whose best detection's centre lies in a labelled box "
       "(ARL-TN-0474 Table 1 layout; mean over the sequences with labels).\n\n";
  header("mean");
  o << std::fixed << std::setprecision(2);
  for (const std::string& m : methods) {
    o << "| " << m << " |";
    for (const std::string& s : sequences) cell(fraction, m, s);
    o << " " << meanFraction(m) << " |\n";
  }
  o << "\nAverage precision over every scored hypothesis (after NMS), centre criterion:\n\n";
  header("-");
  for (const std::string& m : methods) {
    o << "| " << m << " |";
    for (const std::string& s : sequences) cell(ap, m, s);
    o << " - |\n";
  }
  o << "\nAverage precision, PASCAL VOC (IoU >= " << voc_iou << ", all-point), per sequence and pooled ("
    << voc_positives << " labelled boxes):\n\n";
  header("all");
  for (const std::string& m : methods) {
    o << "| " << m << " |";
    for (const std::string& s : sequences) cell(voc_ap, m, s);
    o << " " << voc_ap_all.at(m) << " |\n";
  }
  o << "\nFrames (labelled / total):";
  for (const std::string& s : sequences) o << " " << s << " " << labelled_frames.at(s) << "/" << frames.at(s) << ";";
  o << "\n" << outcomesMarkdown(*this);
  return o.str();
}

std::string Table1::toCsv() const {
  std::ostringstream o;
  o << "method,mode,sequence,labelled_frames,frames,fraction,ap_centre,ap_voc\n";
  o << std::setprecision(6);
  for (const std::string& m : methods)
    for (const std::string& s : sequences)
      o << csvField(m) << "," << csvField(mode.count(m) ? mode.at(m) : "") << "," << csvField(s) << ","
        << labelled_frames.at(s) << "," << frames.at(s) << "," << fraction.at(m).at(s) << "," << ap.at(m).at(s) << ","
        << voc_ap.at(m).at(s) << "\n";
  return o.str();
}

std::string Table1::framesCsv() const {
  std::ostringstream o;
  o << "sequence,timestamp,method,x,y,w,h,score,outcome\n";
  for (const FrameRecord& r : records) {
    char ts[64];
    std::snprintf(ts, sizeof ts, "%.6f", r.timestamp);
    o << csvField(r.sequence) << "," << ts << "," << csvField(r.method) << ",";
    if (r.box) {
      o << r.box->x << "," << r.box->y << "," << r.box->width << "," << r.box->height << ","
        << std::setprecision(6) << r.score;
    } else {
      o << ",,,,";
    }
    o << "," << outcomeName(r.outcome) << "\n";
  }
  return o.str();
}

}  // namespace rgbd
